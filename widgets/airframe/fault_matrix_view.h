#pragma once
// Dock contents for the fault matrix: order / sign / filter controls, the table (sortable), a
// summary line per order with the paper's percentages, copy and CSV export. Selecting a row makes
// that fault the Document's current fault (shown in every view).
#include <QWidget>
#include <functional>

class QTableView;
class QComboBox;
class QSpinBox;
class QLabel;

namespace mavrisk::studio {
class Document;
}  // namespace mavrisk::studio

namespace mavrisk::widgets {

class FaultTableModel;
class FaultFilterProxy;

class FaultMatrixView : public QWidget {
    Q_OBJECT
public:
    explicit FaultMatrixView(studio::Document* document, QWidget* parent = nullptr);

    QTableView* table() const { return table_; }
    FaultTableModel* model() const { return model_; }
    FaultFilterProxy* proxy() const { return proxy_; }
    QComboBox* orderBox() const { return maxOrder_; }
    QComboBox* signBox() const { return sign_; }
    QComboBox* orderFilter() const { return orderFilter_; }
    QComboBox* classFilter() const { return classFilter_; }
    QSpinBox* rotorFilter() const { return rotorFilter_; }
    QLabel* summaryLabel() const { return summary_; }

    // Tab-separated selected rows with a header line (what Ctrl+C puts on the clipboard).
    QString selectionAsText() const;
    // CSV of the rows shown (filter and sort applied), units in the header, sign stated.
    QString visibleRowsAsCsv() const;
    void copySelection();
    void exportCsv(const QString& path);

signals:
    void exportFailed(const QString& message);

private:
    void applyFilter(const std::function<void()>& change);
    void selectCurrentFault();
    void updateSummary();
    void onRowSelected();
    void fitNameColumn();

    studio::Document* document_;
    FaultTableModel* model_;
    FaultFilterProxy* proxy_;
    QTableView* table_;
    QComboBox *maxOrder_, *sign_, *orderFilter_, *classFilter_;
    QSpinBox* rotorFilter_;
    QLabel* summary_;
    bool selecting_ = false;
};

}  // namespace mavrisk::widgets
