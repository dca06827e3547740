#pragma once
// Layout search (dock "Layout search"; docs/engine.md): the settings of core/search (rotor count,
// spin strings, arm-offset / cant / dihedral grids, arm length, fault order, wrench model) over the project's
// physical parameters; Run / Cancel in a BackgroundJob with progress; the Pareto front (or every
// layout) as a table and a scatter plot of worst single-fault margin against the double faults kept
// controllable; Apply replaces the project's airframe with the chosen layout as ONE undoable command
// (Document::editAirframe). What the panel computes, `mavrisk search` computes too (docs/cli.md).
#include <QWidget>
#include <memory>
#include <optional>

#include "core/search/layout_search.h"

class QCheckBox;
class QChartView;
class QComboBox;
class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;
class QScatterSeries;
class QSpinBox;
class QTableWidget;
class QValueAxis;

namespace mavrisk::studio {
template <class T>
class BackgroundJob;
class Document;
template <class T>
struct JobOutcome;
}  // namespace mavrisk::studio

namespace mavrisk::widgets {

class LayoutSearchPanel : public QWidget {
    Q_OBJECT
public:
    enum Column {
        Rank,
        Spins,
        Offset,
        Cant,
        Dihedral,
        WorstSingle,
        WorstFault,
        DoubleControllable,
        DoubleStabilizable,
        MeanMargin,
        MaxThrust,
        ColumnCount
    };

    explicit LayoutSearchPanel(studio::Document* document, QWidget* parent = nullptr);
    ~LayoutSearchPanel() override;

    // The form (the tests drive it through these, as a person would through the fields).
    void setRotorCount(int n);
    // "all", "balanced", or strings of P and N separated by commas.
    void setSpins(const QString& text);
    void setGrids(const QString& armOffsets, const QString& cants, const QString& dihedrals);
    // Empty: the project's mean rotor distance.
    void setArmLength(const QString& metres);
    void setMaxFaultOrder(int k);
    void setShowAll(bool all);
    // The wrench model the layouts are scored with: the paper's 4-D one or with the lateral forces (6-D).
    void setWrenchModel(WrenchModel model);

    // The form as engine settings over the project's physical parameters; nullopt with the message
    // naming the field when unusable.
    std::optional<search::SearchSettings> settings(QString* message) const;

    // Starts the search in the background; false (message shown) when the settings are unusable.
    bool run();
    void cancel();
    bool isRunning() const;
    using Job = studio::BackgroundJob<std::shared_ptr<const search::SearchResult>>;
    Job* job() const { return job_; }
    const std::shared_ptr<const search::SearchResult>& result() const { return result_; }

    QTableWidget* table() const { return table_; }
    QChartView* chartView() const { return chartView_; }
    QScatterSeries* frontSeries() const { return frontSeries_; }
    QScatterSeries* otherSeries() const { return otherSeries_; }
    QValueAxis* xAxis() const { return xAxis_; }
    QValueAxis* yAxis() const { return yAxis_; }
    QProgressBar* progressBar() const { return progress_; }
    QString message() const;

    // Replaces the project's airframe with the layout of this rank (one undoable command); returns
    // the document's message when refused, empty on success.
    QString applyRank(int rank);
    // The layout of the selected table row.
    QString applySelected();
    // The rank of the selected row, 0 when none.
    int selectedRank() const;

signals:
    void searchFinished();
    void layoutApplied(int rank);

private:
    void onFinished(const studio::JobOutcome<std::shared_ptr<const search::SearchResult>>& outcome);
    void showResult();
    void setMessage(const QString& text);
    void updateButtons();
    void takeProjectDefaults();

    studio::Document* document_;
    QSpinBox* rotors_;
    QComboBox* spins_;
    QLineEdit *offsets_, *cants_, *dihedrals_, *armLength_;
    QSpinBox* maxOrder_;
    QComboBox* wrench_;
    QCheckBox* showAll_;
    QPushButton *runButton_, *cancelButton_, *applyButton_;
    QProgressBar* progress_;
    QLabel* message_;
    QTableWidget* table_;
    QChartView* chartView_;
    QScatterSeries *frontSeries_, *otherSeries_;
    QValueAxis *xAxis_, *yAxis_;
    Job* job_;
    std::shared_ptr<const search::SearchResult> result_;
    bool cancelled_ = false;
    // The airframe the "Applied ..." line speaks of: once the project's is another (undo, edit), it goes.
    std::optional<Airframe> applied_;
};

}  // namespace mavrisk::widgets
