#pragma once
// Pre-flight fault audit (docs/fault-audit.md), read-only: the engine's fault audit of the project's airframe up
// to the fault matrix's order, computed in a background job whenever the airframe or the order changes, shown as
// the engine's table (core faultAuditTable) with the selected case's reasons below it.
#include <QWidget>
#include <memory>

#include "core/analysis/fault_audit.h"

class QLabel;
class QTableView;
class QTextBrowser;

namespace mavrisk::studio {
class Document;
template <class T>
class BackgroundJob;
}  // namespace mavrisk::studio

namespace mavrisk::widgets {

class TableModel;

class FaultAuditPanel : public QWidget {
    Q_OBJECT
public:
    explicit FaultAuditPanel(studio::Document* document, QWidget* parent = nullptr);
    ~FaultAuditPanel() override;

    QTableView* table() const { return table_; }
    TableModel* model() const { return model_; }
    QLabel* statusLabel() const { return status_; }
    QTextBrowser* reasons() const { return reasons_; }
    // The audit shown, or null before the first one finishes (or after an airframe it refused).
    const std::shared_ptr<const FaultAudit>& audit() const { return audit_; }
    bool isRunning() const;

signals:
    void auditUpdated();  // a new audit is shown (or the refusal of the airframe)

private:
    void recompute();
    void showReasons();

    studio::Document* document_;
    studio::BackgroundJob<std::shared_ptr<const FaultAudit>>* job_;
    TableModel* model_;
    QTableView* table_;
    QLabel* status_;
    QTextBrowser* reasons_;
    std::shared_ptr<const FaultAudit> audit_;
};

}  // namespace mavrisk::widgets
