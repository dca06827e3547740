#pragma once
// Geometry optimiser (dock "Optimise", beside the layout search; docs/engine.md): the
// settings of core/optimise (variables, symmetry, objective, wrench model, constraints, starts and
// seed) for the project's airframe; Run / Cancel in a BackgroundJob with progress and the best
// objective so far; the variables at the start and the optimum, the exact analysis of both, and a
// top view of the optimum over the current layout; Apply replaces the project's airframe with the
// optimum as ONE undoable command (Document::editAirframe); the main window draws previewAirframe()
// in the rotor editor too. What the panel computes, `mavrisk
// optimize` computes too (docs/cli.md).
#include <QWidget>
#include <map>
#include <memory>
#include <optional>

#include "core/optimise/geometry_optimiser.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTableWidget;

namespace mavrisk::studio {
template <class T>
class BackgroundJob;
class Document;
template <class T>
struct JobOutcome;
}  // namespace mavrisk::studio

namespace mavrisk::widgets {

// Top view of two layouts: the current one dashed, the candidate in colour, each rotor's disc at its
// position and its thrust axis' horizontal lean as a line from the centre (half the longest arm per
// 45 degrees of tilt).
class GeometryPreview : public QWidget {
    Q_OBJECT
public:
    explicit GeometryPreview(QWidget* parent = nullptr);
    void setLayouts(const Airframe& current, const std::optional<Airframe>& candidate);
    const std::optional<Airframe>& candidate() const { return candidate_; }
    QSize sizeHint() const override { return {240, 240}; }

protected:
    void paintEvent(QPaintEvent* event) override;

private:
    Airframe current_;
    std::optional<Airframe> candidate_;
};

class GeometryOptimiserPanel : public QWidget {
    Q_OBJECT
public:
    enum Column { Variable, Start, Optimum, ColumnCount };

    explicit GeometryOptimiserPanel(studio::Document* document, QWidget* parent = nullptr);
    ~GeometryOptimiserPanel() override;

    // The form (the tests drive it through these, as a person would through the fields).
    void setVaried(const std::vector<optimise::VariableKind>& kinds);
    void setSymmetry(optimise::Symmetry symmetry);
    // Objective with its fault order (WorstOrder, Fmea, MinPower) and, for MinPower, the margin.
    void setObjective(optimise::ObjectiveKind objective, int faultOrder = 1, double minMargin = 0);
    void setWrenchModel(WrenchModel model, bool fullActuation = false);
    // Empty: no constraint.
    void setPropDiameter(const QString& metres);
    void setMinHoverThrustRatio(double ratio);
    void setStarts(int starts, int seed = 1);

    // The form as engine settings for the project's airframe; nullopt with the message naming the
    // field when unusable (the engine's own validation included).
    std::optional<optimise::OptimiseSettings> settings(QString* message) const;

    // Starts the optimisation in the background; false (message shown) when the settings are unusable.
    bool run();
    void cancel();
    bool isRunning() const;
    using Job = studio::BackgroundJob<std::shared_ptr<const optimise::OptimiseResult>>;
    Job* job() const { return job_; }
    const std::shared_ptr<const optimise::OptimiseResult>& result() const { return result_; }

    QTableWidget* table() const { return table_; }
    GeometryPreview* preview() const { return preview_; }
    QProgressBar* progressBar() const { return progress_; }
    QString message() const;
    QString summary() const;

    // Replaces the project's airframe with the optimum (one undoable command); the message when
    // refused (no result, or the airframe changed since the run), empty on success.
    QString apply();

    // The optimum to show over the current layout: nullopt without a result, once applied, or when
    // the airframe was edited since the run (it would no longer be the optimum of this frame).
    std::optional<Airframe> previewAirframe() const;

signals:
    void optimisationFinished();
    void geometryApplied();
    void previewChanged();  // previewAirframe() may have changed

private:
    void onFinished(const studio::JobOutcome<std::shared_ptr<const optimise::OptimiseResult>>& outcome);
    void showResult();
    void setMessage(const QString& text);
    void updateButtons();
    void takeProjectDefaults();

    studio::Document* document_;
    std::map<optimise::VariableKind, QCheckBox*> vary_;
    QComboBox *symmetry_, *objective_, *wrench_;
    QSpinBox *order_, *starts_, *seed_;
    QLineEdit *minMargin_, *propDiameter_;
    QDoubleSpinBox* minThrustRatio_;
    QCheckBox* fullActuation_;
    QPushButton *runButton_, *cancelButton_, *applyButton_;
    QProgressBar* progress_;
    QLabel *message_, *summary_;
    QTableWidget* table_;
    GeometryPreview* preview_;
    Job* job_;
    std::shared_ptr<const optimise::OptimiseResult> result_;
    Airframe resultStart_;  // the airframe the result was computed from
    bool cancelled_ = false;
};

}  // namespace mavrisk::widgets
