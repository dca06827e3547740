#include "widgets/airframe/fault_audit_panel.h"

#include <QHeaderView>
#include <QItemSelectionModel>
#include <QLabel>
#include <QSplitter>
#include <QTableView>
#include <QTextBrowser>
#include <QVBoxLayout>
#include <algorithm>

#include "studio/background_job.h"
#include "studio/document.h"
#include "widgets/common/table_model.h"

namespace mavrisk::widgets {

FaultAuditPanel::FaultAuditPanel(studio::Document* document, QWidget* parent)
    : QWidget(parent),
      document_(document),
      job_(new studio::BackgroundJob<std::shared_ptr<const FaultAudit>>(this)),
      model_(new TableModel(this)),
      table_(new QTableView),
      status_(new QLabel),
      reasons_(new QTextBrowser) {
    setObjectName(QStringLiteral("faultAuditPanel"));
    table_->setObjectName(QStringLiteral("faultAuditTable"));
    table_->setModel(model_);
    table_->setSelectionBehavior(QAbstractItemView::SelectRows);
    table_->setSelectionMode(QAbstractItemView::SingleSelection);
    table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
    table_->verticalHeader()->setVisible(false);
    table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    status_->setObjectName(QStringLiteral("faultAuditStatus"));
    status_->setWordWrap(true);
    reasons_->setObjectName(QStringLiteral("faultAuditReasons"));
    reasons_->setOpenLinks(false);
    reasons_->setPlaceholderText(tr("Select a case to read why each setting fits."));

    auto* splitter = new QSplitter(Qt::Vertical);
    splitter->addWidget(table_);
    splitter->addWidget(reasons_);
    splitter->setStretchFactor(0, 3);
    splitter->setStretchFactor(1, 1);
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(4, 4, 4, 4);
    layout->addWidget(status_);
    layout->addWidget(splitter, 1);

    job_->setOnFinished([this](const studio::JobOutcome<std::shared_ptr<const FaultAudit>>& outcome) {
        if (outcome.value) {
            audit_ = *outcome.value;
            model_->setTable(faultAuditTable(*audit_));
            int nearSingular = 0, shortOfThrust = 0;
            for (const FaultAuditCase& c : audit_->cases) {
                nearSingular += c.allocation.nearSingular;
                shortOfThrust += !c.ardupilot.thrustMarginOk;
            }
            status_->setText(tr("%1 cases up to order %2: %3 near-singular allocations (condition above %4), "
                                "thrust margin short in %5. Hover the PX4 and ArduPilot cells for the reasons.")
                                 .arg(audit_->cases.size())
                                 .arg(audit_->settings.maxOrder)
                                 .arg(nearSingular)
                                 .arg(audit_->settings.conditionLimit)
                                 .arg(shortOfThrust));
        } else {
            audit_.reset();
            model_->setTable(Table{});
            status_->setText(tr("No audit: %1").arg(outcome.error));
        }
        reasons_->clear();
        emit auditUpdated();
    });
    connect(table_->selectionModel(), &QItemSelectionModel::selectionChanged, this, &FaultAuditPanel::showReasons);
    connect(document_, &studio::Document::projectChanged, this, &FaultAuditPanel::recompute);
    connect(document_, &studio::Document::maxFaultOrderChanged, this, &FaultAuditPanel::recompute);
    recompute();
}

FaultAuditPanel::~FaultAuditPanel() = default;

bool FaultAuditPanel::isRunning() const { return job_->isBusy(); }

void FaultAuditPanel::recompute() {
    const Airframe airframe = document_->airframe();
    FaultAuditSettings settings;
    settings.maxOrder = std::clamp(document_->maxFaultOrder(), 0, airframe.rotorCount());
    status_->setText(tr("Auditing every fault up to order %1 …").arg(settings.maxOrder));
    job_->submit(
        [airframe, settings](ProgressSink& progress) {
            return std::make_shared<const FaultAudit>(auditFaults(airframe, settings, &progress));
        },
        true);
}

void FaultAuditPanel::showReasons() {
    const QModelIndexList rows = table_->selectionModel()->selectedRows();
    if (!audit_ || rows.isEmpty()) {
        reasons_->clear();
        return;
    }
    const int row = rows.front().row();
    if (row < 0 || row >= static_cast<int>(audit_->cases.size())) return;
    const FaultAuditCase& c = audit_->cases[static_cast<std::size_t>(row)];
    auto line = [](const QString& head, const std::string& text) {
        return text.empty()
                   ? QString()
                   : QStringLiteral("<p><b>%1</b> %2</p>").arg(head, QString::fromStdString(text).toHtmlEscaped());
    };
    reasons_->setHtml(QStringLiteral("<p><b>%1</b></p>").arg(QString::fromStdString(c.fault.name()).toHtmlEscaped()) +
                      line(tr("PX4 CA_FAILURE_MODE:"), c.px4.reason) +
                      line(tr("Opposite motor:"), c.px4.oppositeReason) + line(tr("ArduPilot:"), c.ardupilot.reason));
}

}  // namespace mavrisk::widgets
