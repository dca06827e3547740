#pragma once
// The planner comparison's settings: step (a)'s fault modes of interest (all single, all double, or
// a list such as "M1, M3, 2+5, M4:40%", parsed by core/analysis/faults.h), optional per-rotor
// failure probabilities (FMEA), the wrench model and RSP* rounds (the project's planner block, one
// undoable command each), contingency-ready minimum times (the block's require_contingency: on/off,
// grid step, detector), and the run's own choices kept in the form: minimum-time search or a fixed
// time, and both wrench models side by side.
#include <Eigen/Core>
#include <QWidget>
#include <optional>
#include <string>
#include <vector>

#include "core/analysis/faults.h"
#include "core/planning/flat_map.h"

class QCheckBox;
class QComboBox;
class QGridLayout;
class QGroupBox;
class QLineEdit;
class QRadioButton;
class QSpinBox;
class QTableWidget;

namespace mavrisk {
struct PlanRequest;
}
namespace mavrisk::studio {
class Document;
}

namespace mavrisk::widgets {

class DetectionChoice;

class PlannerSettingsForm : public QWidget {
    Q_OBJECT
public:
    enum ModeChoice { AllSingle, AllDouble, List };

    explicit PlannerSettingsForm(studio::Document* document, QWidget* parent = nullptr);

    // Each returns the refusal shown (empty when applied or unchanged).
    QString setModeChoice(ModeChoice choice, const QString& listText = {});
    ModeChoice modeChoice() const;
    QString setFailureProbabilities(const std::vector<double>& perRotor, double minimumModeProbability);
    QString setRspStarMaxRounds(int rounds);
    // The wrench the planners impose the admissible sets on and readiness is measured with.
    QString setWrenchModel(planning::WrenchModel model);
    planning::WrenchModel wrenchModel() const;
    // Minimum-time search (none) or every planner at one time [s].
    void setFixedTime(std::optional<double> t_s);
    void setBothModels(bool on);
    bool bothModels() const;
    // Drag in the exact wrench, with design winds [m/s] in {g} (the planner block's aerodynamics and
    // design_winds): one undoable edit; the refusal names the field.
    QString setPlannerAir(bool enabled, const std::vector<Eigen::Vector3d>& designWinds_mps);
    // Contingency-ready minimum times (the planner block's require_contingency): on or off, the
    // fault-time grid step [s] and the detector's spec (empty: the plan flights'), one undoable edit;
    // the refusal names the field.
    QString setRequireContingency(bool enabled, double step_s, const std::string& detection = {});
    // The run's choices into `request`; the refusal naming the field when they are unusable.
    QString fillRequest(PlanRequest& request) const;

signals:
    // A refusal to show, or empty when the last edit was accepted.
    void messageChanged(const QString& message);

public slots:
    void refresh();

private:
    QString applyPlanner(const std::vector<std::string>& modes, const std::vector<double>& probabilities,
                         double minimumProbability, int rounds, const QString& text);
    void applyListText();
    void applyProbabilityFields();
    void rebuildRotorBoxes(int rotorCount);
    QString report(const QString& message);

    studio::Document* document_;
    QRadioButton *allSingle_ = nullptr, *allDouble_ = nullptr, *list_ = nullptr;
    QLineEdit* listText_ = nullptr;
    QWidget* rotorBoxHolder_ = nullptr;
    QGridLayout* rotorBoxLayout_ = nullptr;
    std::vector<QCheckBox*> rotorBoxes_;
    QGroupBox* fmea_ = nullptr;
    QTableWidget* probabilities_ = nullptr;
    QLineEdit* minimumProbability_ = nullptr;
    QRadioButton *minimumTime_ = nullptr, *fixedTimeButton_ = nullptr;
    QLineEdit* fixedTime_ = nullptr;
    QSpinBox* rspRounds_ = nullptr;
    QComboBox* wrenchModel_ = nullptr;
    QCheckBox* bothModels_ = nullptr;
    QCheckBox* planInAir_ = nullptr;
    QLineEdit* designWinds_ = nullptr;
    QCheckBox* requireContingency_ = nullptr;
    QLineEdit* contingencyStep_ = nullptr;
    DetectionChoice* contingencyDetection_ = nullptr;
    bool refreshing_ = false;
};

}  // namespace mavrisk::widgets
