#include "widgets/mission/contingency_map_view.h"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QEvent>
#include <QHBoxLayout>
#include <QHelpEvent>
#include <QLabel>
#include <QLineEdit>
#include <QMouseEvent>
#include <QPainter>
#include <QProgressBar>
#include <QPushButton>
#include <QScrollArea>
#include <QToolTip>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <ctime>

#include "core/analysis/faults.h"
#include "core/planning/design_store.h"
#include "core/project/contingency_store.h"
#include "studio/background_job.h"
#include "studio/document.h"
#include "widgets/common/branch_colours.h"
#include "widgets/common/number_text.h"
#include "widgets/common/plot_frame.h"

namespace mavrisk::widgets {

namespace {

using planning::BranchKind;
using planning::ContingencyCell;
using planning::ContingencyTree;

constexpr BranchKind kBranchKinds[] = {BranchKind::Continue, BranchKind::Stop, BranchKind::None};

// Where the cells of a tree sit: one column per fault time of the grid, one row per mode.
struct MapGeometry {
    QRectF plot;
    QRectF legend;
    int columns = 0, rows = 0;
    double step_s = 1;
    double span_s = 1;  // columns x step: the x axis ends where the last cell does
    double xOf(double t) const { return plot.left() + t / span_s * plot.width(); }
    QRectF cellRect(const ContingencyCell& c) const {
        const double w = plot.width() / std::max(1, columns), h = plot.height() / std::max(1, rows);
        const int column = static_cast<int>(std::lround(c.faultTime_s / step_s));
        return QRectF(plot.left() + column * w, plot.top() + c.mode * h, w, h);
    }
};

MapGeometry layoutContingencyMap(const QRectF& area, const ContingencyTree& tree, const QFontMetrics& fm) {
    MapGeometry g;
    g.rows = static_cast<int>(tree.modes.size());
    g.step_s = tree.settings.step_s > 0 ? tree.settings.step_s : 1;
    g.columns = static_cast<int>(planning::contingencyFaultTimes(tree.planDuration_s, g.step_s).size());
    for (const ContingencyCell& c : tree.cells)
        g.columns = std::max(g.columns, static_cast<int>(std::lround(c.faultTime_s / g.step_s)) + 1);
    g.span_s = std::max(1, g.columns) * g.step_s;
    int labelWidth = fm.horizontalAdvance(QStringLiteral("M1"));
    for (const std::string& m : tree.modes)
        labelWidth = std::max(labelWidth, fm.horizontalAdvance(QString::fromStdString(m)));
    const double left = area.left() + fm.height() + 10 + labelWidth;  // rotated "fault mode" + names
    const double top = area.top() + 2 * fm.height() + 12;             // title, legend
    const double bottom = area.bottom() - (2 * fm.height() + 12);     // tick labels and the axis title
    const double right = area.right() - 8;
    g.plot = QRectF(left, top, std::max(10.0, right - left), std::max(10.0, bottom - top));
    g.legend = QRectF(left, area.top() + fm.height() + 6, right - left, fm.height() + 4);
    return g;
}

// `cut` collects the texts that did not fit where they were drawn (tests of the layout).
void paintContingencyMap(QPainter& p, const QRectF& area, const ContingencyTree& tree, int selectedCell,
                         QStringList* cut = nullptr) {
    const QFontMetrics fm(p.font());
    const auto fits = [&](const QString& text, double width) {
        if (cut && fm.horizontalAdvance(text) > width) *cut << text;
    };
    p.fillRect(area, Qt::white);
    p.setPen(Qt::black);
    if (tree.cells.empty() || tree.modes.empty()) {
        p.drawText(area, Qt::AlignCenter | Qt::TextWordWrap, QObject::tr("The tree has no cells."));
        return;
    }
    const MapGeometry g = layoutContingencyMap(area, tree, fm);
    const QString title =
        QObject::tr("Contingency of %1 (T = %2 s): %3 cells, continue %4, stop %5, none %6 · %7")
            .arg(QString::fromStdString(tree.planner))
            .arg(tree.planDuration_s, 0, 'f', 2)
            .arg(tree.cells.size())
            .arg(tree.count(BranchKind::Continue))
            .arg(tree.count(BranchKind::Stop))
            .arg(tree.count(BranchKind::None))
            .arg(tree.ready() ? QObject::tr("contingency-ready") : QObject::tr("not contingency-ready"));
    fits(title, area.width());
    p.drawText(QRectF(area.left(), area.top() + 2, area.width(), fm.height() + 4), Qt::AlignHCenter | Qt::AlignTop,
               fm.elidedText(title, Qt::ElideRight, static_cast<int>(area.width())));

    // Legend: one swatch per kind, left to right.
    double x = g.legend.left();
    for (BranchKind k : kBranchKinds) {
        const QRectF swatch(x, g.legend.top() + 2, fm.height(), fm.height() - 2);
        p.fillRect(swatch, branches::kindColour(k));
        p.setPen(QColor(90, 90, 90));
        p.drawRect(swatch);
        p.setPen(Qt::black);
        const QString text = branches::kindLegend(k);
        p.drawText(QRectF(swatch.right() + 4, g.legend.top(), fm.horizontalAdvance(text) + 4, fm.height() + 4),
                   Qt::AlignLeft | Qt::AlignVCenter, text);
        x = swatch.right() + 4 + fm.horizontalAdvance(text) + 18;
        if (cut && x - 18 > area.right()) *cut << text;
    }

    // Cells (neighbours overlap by a fraction of a pixel so no seams show), grid lines between rows.
    for (const ContingencyCell& c : tree.cells)
        p.fillRect(g.cellRect(c).adjusted(0, 0, 0.6, 0.6), branches::kindColour(c.branch.kind));
    p.setPen(QPen(Qt::white, 1));
    // Column boundaries where the cells are wide enough to tell apart (neighbours of one kind merge).
    if (g.plot.width() / std::max(1, g.columns) >= 6)
        for (int k = 1; k < g.columns; ++k) {
            const double cx = g.plot.left() + k * g.plot.width() / g.columns;
            p.drawLine(QPointF(cx, g.plot.top()), QPointF(cx, g.plot.bottom()));
        }
    for (int m = 1; m < g.rows; ++m) {
        const double y = g.plot.top() + m * g.plot.height() / g.rows;
        p.drawLine(QPointF(g.plot.left(), y), QPointF(g.plot.right(), y));
    }
    p.setPen(QPen(QColor(90, 90, 90), 1));
    p.setBrush(Qt::NoBrush);
    p.drawRect(g.plot);
    if (selectedCell >= 0 && selectedCell < static_cast<int>(tree.cells.size())) {
        const QRectF r = g.cellRect(tree.cells[static_cast<std::size_t>(selectedCell)]);
        p.setPen(QPen(Qt::white, 4));
        p.drawRect(r.adjusted(1, 1, -1, -1));
        p.setPen(QPen(Qt::black, 2));
        p.drawRect(r.adjusted(1, 1, -1, -1));
    }

    // Mode names on the left (every row when they fit).
    const double rh = g.plot.height() / std::max(1, g.rows);
    const int every = std::max(1, static_cast<int>(std::ceil(fm.height() / std::max(1.0, rh))));
    p.setPen(Qt::black);
    for (int m = 0; m < g.rows; m += every)
        p.drawText(QRectF(area.left(), g.plot.top() + m * rh, g.plot.left() - area.left() - 4, rh),
                   Qt::AlignRight | Qt::AlignVCenter | Qt::TextDontClip,
                   QString::fromStdString(tree.modes[static_cast<std::size_t>(m)]));
    p.save();
    p.translate(area.left() + fm.height() * 0.5 + 2, g.plot.center().y());
    p.rotate(-90);
    p.drawText(QRectF(-150, -fm.height() / 2.0, 300, fm.height()), Qt::AlignCenter, QObject::tr("fault mode"));
    p.restore();

    // Fault-time axis [s].
    const double step = niceStep(g.span_s, std::max(2, static_cast<int>(g.plot.width() / 70)));
    for (double t = 0; t <= g.span_s + 1e-9; t += step) {
        const double tx = g.xOf(t);
        p.drawLine(QPointF(tx, g.plot.bottom()), QPointF(tx, g.plot.bottom() + 4));
        p.drawText(QRectF(tx - 30, g.plot.bottom() + 4, 60, fm.height()), Qt::AlignHCenter | Qt::AlignTop,
                   tickText(t, step));
    }
    const QString axisTitle =
        QObject::tr("fault time t [s] (each cell: a fault at t, its branch from t + %1 s detection delay)")
            .arg(tree.settings.detectionDelay_s, 0, 'g', 3);
    fits(axisTitle, g.plot.width());
    p.drawText(QRectF(g.plot.left(), g.plot.bottom() + 4 + fm.height(), g.plot.width(), fm.height() + 4),
               Qt::AlignHCenter | Qt::AlignTop, axisTitle);
}

QString contingencyTooltip(const ContingencyTree& tree, const ContingencyCell& c) {
    const planning::Branch& b = c.branch;
    QString text = QObject::tr("%1 · %2 failing at %3 s · branch from %4 s\n")
                       .arg(QString::fromStdString(tree.planner),
                            QString::fromStdString(tree.modes[static_cast<std::size_t>(c.mode)]))
                       .arg(c.faultTime_s, 0, 'f', 2)
                       .arg(c.detectionTime_s, 0, 'f', 2);
    if (b.exists()) {
        text += QObject::tr("%1: %2 s long, min margin %3 [N, N m]")
                    .arg(QLatin1String(planning::branchKindName(b.kind)))
                    .arg(b.duration_s, 0, 'f', 2)
                    .arg(fixedNumber(b.minMargin, 3));
        if (b.kind == BranchKind::Stop)
            text += QObject::tr("\nholds at [%1, %2, %3] m")
                        .arg(b.end[0], 0, 'f', 2)
                        .arg(b.end[1], 0, 'f', 2)
                        .arg(b.end[2], 0, 'f', 2);
        text += QObject::tr("\nClick: draw this branch in the 3D path view");
    } else {
        // The reason names each kind's failure; long SCP messages are wrapped for the tooltip.
        QString reason = QString::fromStdString(b.reason);
        reason.replace(QStringLiteral("; stop:"), QStringLiteral(";\nstop:"));
        text += QObject::tr("none: no way out\n%1").arg(reason);
    }
    return text;
}

}  // namespace

QImage renderContingencyMap(const ContingencyTree& tree, const QSize& size) {
    QImage image(size, QImage::Format_ARGB32_Premultiplied);
    image.fill(Qt::white);
    QPainter p(&image);
    p.setRenderHint(QPainter::Antialiasing, false);
    QFont font = p.font();
    font.setPixelSize(std::clamp(size.height() / 30, 11, 16));
    p.setFont(font);
    paintContingencyMap(p, QRectF(4, 4, size.width() - 8, size.height() - 8), tree, -1);
    return image;
}

class ContingencyMapCanvas : public QWidget {
public:
    explicit ContingencyMapCanvas(ContingencyMapView* view) : QWidget(view), view_(view) {
        setMouseTracking(true);
        setMinimumSize(360, 160);
        setAttribute(Qt::WA_OpaquePaintEvent);
    }
    QRectF area() const { return QRectF(4, 4, width() - 8, height() - 8); }
    int selectedCell() const {
        return view_->document_->shownBranchPlanner() == view_->planner_->currentText()
                   ? view_->document_->shownBranchCellIndex()
                   : -1;
    }

protected:
    void paintEvent(QPaintEvent*) override {
        QPainter p(this);
        p.fillRect(rect(), Qt::white);
        const ContingencyTree* tree = view_->shownTree();
        if (!tree) {
            p.setPen(QColor(80, 80, 80));
            p.drawText(rect().adjusted(20, 10, -20, -10), Qt::AlignCenter | Qt::TextWordWrap,
                       view_->document_->project().design
                           ? tr("No contingency tree of this plan: Compute plans a recovery branch for every fault "
                                "mode at every fault time (continue to the mission's end, else stop and hold, "
                                "else none) and stores it with the design.")
                           : tr("Run the planner comparison (Planner dock) first: the contingency tree branches "
                                "from its plans."));
            return;
        }
        cut_.clear();
        paintContingencyMap(p, area(), *tree, selectedCell(), &cut_);
    }
    bool event(QEvent* e) override {
        if (e->type() == QEvent::ToolTip) {
            auto* help = static_cast<QHelpEvent*>(e);
            const int cell = view_->cellAt(help->pos());
            if (cell < 0) {
                QToolTip::hideText();
                e->ignore();
                return true;
            }
            QToolTip::showText(help->globalPos(), view_->cellToolTip(cell), this);
            return true;
        }
        return QWidget::event(e);
    }
    void mousePressEvent(QMouseEvent* e) override {
        if (e->button() == Qt::LeftButton) view_->onCellClicked(e->position().toPoint());
    }

public:
    QStringList cut_;  // of the last paint

private:
    ContingencyMapView* view_;
};

ContingencyMapView::ContingencyMapView(studio::Document* document, QWidget* parent)
    : QWidget(parent), document_(document), job_(new studio::BackgroundJob<ContingencyResult>(this)) {
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);
    auto* bar = new QHBoxLayout;
    bar->addWidget(new QLabel(tr("Plan:")));
    planner_ = new QComboBox;
    planner_->setToolTip(tr("The plan whose contingency tree is shown and computed"));
    planner_->setSizeAdjustPolicy(QComboBox::AdjustToContents);
    bar->addWidget(planner_);
    bar->addWidget(new QLabel(tr("Step:")));
    step_ = new QDoubleSpinBox;
    step_->setRange(0.05, 30);
    step_->setDecimals(2);
    step_->setSingleStep(0.25);
    step_->setValue(planning::ContingencySettings{}.step_s);
    step_->setSuffix(tr(" s"));
    step_->setToolTip(tr("The fault-time grid: a cell every step seconds along the plan (CLI: contingency --step)"));
    bar->addWidget(step_);
    bar->addWidget(new QLabel(tr("Modes:")));
    modes_ = new QLineEdit;
    modes_->setPlaceholderText(tr("modes of interest"));
    modes_->setToolTip(
        tr("Fault modes of the tree, e.g. \"M1, M3, 1+2\"; empty: the design's modes of interest (CLI: --modes)"));
    modes_->setMinimumWidth(120);
    bar->addWidget(modes_, 1);
    computeButton_ = new QPushButton(tr("Compute"));
    computeButton_->setToolTip(
        tr("Plan the tree in the background (detection delay of the Simulation dock's detector) and store it "
           "with the design: one undoable step"));
    cancelButton_ = new QPushButton(tr("Cancel"));
    cancelButton_->setEnabled(false);
    clearBranch_ = new QPushButton(tr("Clear branch"));
    clearBranch_->setToolTip(tr("Remove the drawn branch from the 3D path view"));
    bar->addWidget(computeButton_);
    bar->addWidget(cancelButton_);
    bar->addWidget(clearBranch_);
    layout->addLayout(bar);
    auto* progressRow = new QHBoxLayout;
    progress_ = new QProgressBar;
    progress_->setRange(0, 1000);
    progress_->setTextVisible(false);
    progress_->setMaximumWidth(220);
    progress_->hide();  // while a tree is planned
    stage_ = new QLabel;
    stage_->hide();
    progressRow->addWidget(progress_);
    progressRow->addWidget(stage_, 1);
    layout->addLayout(progressRow);
    banner_ = new QLabel;
    banner_->setObjectName(QStringLiteral("contingencyBanner"));
    banner_->setWordWrap(true);
    banner_->setStyleSheet(QStringLiteral("QLabel { background: #fff3e0; border: 1px solid #e0a060; padding: 3px; }"));
    banner_->hide();
    layout->addWidget(banner_);
    message_ = new QLabel;
    message_->setWordWrap(true);
    message_->hide();
    layout->addWidget(message_);
    summary_ = new QLabel;
    summary_->setWordWrap(true);
    layout->addWidget(summary_);
    canvas_ = new ContingencyMapCanvas(this);
    // Trees of many modes need more height than a dock has: scroll rather than squash the rows (and the
    // dock keeps the small minimum height of its neighbours in the tab group).
    auto* scroll = new QScrollArea;
    scroll->setWidget(canvas_);
    scroll->setWidgetResizable(true);
    scroll->setFrameShape(QFrame::NoFrame);
    scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    layout->addWidget(scroll, 1);

    connect(planner_, &QComboBox::currentIndexChanged, this, [this] {
        if (updatingCombo_) return;
        if (!planner_->currentText().isEmpty()) document_->setSelectedPlanner(planner_->currentText());
        refresh();
    });
    connect(computeButton_, &QPushButton::clicked, this, &ContingencyMapView::compute);
    connect(cancelButton_, &QPushButton::clicked, this, &ContingencyMapView::cancel);
    connect(clearBranch_, &QPushButton::clicked, document_, &studio::Document::clearShownBranch);
    connect(job_, &studio::JobSignals::progressChanged, this, [this](double fraction, const QString& stage) {
        progress_->setValue(static_cast<int>(std::lround(1000 * fraction)));
        setStage(tr("Planning %1: %2").arg(runningPlanner_, stage));
    });
    connect(job_, &studio::JobSignals::busyChanged, this, [this](bool busy) {
        computeButton_->setEnabled(!busy && planner_->count() > 0);
        cancelButton_->setEnabled(busy);
        progress_->setVisible(busy);
        if (!busy) progress_->setValue(0);
    });
    job_->setOnFinished([this](const auto& outcome) { onFinished(outcome); });

    auto rebuild = [this] {
        rebuildCombo();
        refresh();
    };
    for (auto changed : {&studio::Document::designChanged, &studio::Document::projectReplaced,
                         &studio::Document::projectChanged, &studio::Document::missionChanged,
                         &studio::Document::plannerSettingsChanged, &studio::Document::contingencyChanged})
        connect(document_, changed, this, rebuild);
    connect(document_, &studio::Document::projectReplaced, this, [this] {
        if (job_->isBusy()) cancel();  // a tree of the previous project must not land in the new one
        setStage({});
    });
    connect(document_, &studio::Document::shownBranchChanged, this, [this] {
        clearBranch_->setEnabled(document_->shownBranchCell() != nullptr);
        canvas_->update();
    });
    connect(document_, &studio::Document::selectedPlannerChanged, this, [this](const QString& name) {
        const int i = planner_->findText(name);
        if (i >= 0 && i != planner_->currentIndex()) {
            updatingCombo_ = true;
            planner_->setCurrentIndex(i);
            updatingCombo_ = false;
            refresh();
        }
    });
    clearBranch_->setEnabled(false);
    rebuild();
}

ContingencyMapView::~ContingencyMapView() { job_->cancelAndWait(); }

QWidget* ContingencyMapView::mapWidget() const { return canvas_; }
QStringList ContingencyMapView::cutTexts() const { return canvas_->cut_; }
QString ContingencyMapView::bannerText() const { return banner_->isHidden() ? QString() : banner_->text(); }
QString ContingencyMapView::message() const { return message_->isHidden() ? QString() : message_->text(); }
QString ContingencyMapView::summaryText() const { return summary_->text(); }
bool ContingencyMapView::isComputing() const { return job_->isBusy(); }

void ContingencyMapView::setStage(const QString& text) {
    stage_->setText(text);
    stage_->setVisible(!text.isEmpty());
}

void ContingencyMapView::showMessage(const QString& text, bool error) {
    message_->setText(text);
    message_->setStyleSheet(error ? QStringLiteral("color: #b00000") : QString());
    message_->setVisible(!text.isEmpty());
}

void ContingencyMapView::rebuildCombo() {
    const auto& design = document_->project().design;
    const QString previous = planner_->currentText();
    updatingCombo_ = true;
    planner_->clear();
    if (design)
        for (const planning::PlannerRun& r : design->result.atComparison)
            if (r.plan.trajectory) planner_->addItem(QString::fromStdString(r.name));
    int i = planner_->findText(document_->selectedPlanner());
    if (i < 0) i = planner_->findText(previous);
    planner_->setCurrentIndex(i >= 0 ? i : (planner_->count() ? 0 : -1));
    updatingCombo_ = false;
    planner_->setEnabled(planner_->count() > 0);
    computeButton_->setEnabled(planner_->count() > 0 && !job_->isBusy());
}

const ContingencyTree* ContingencyMapView::shownTree() const {
    const auto& stored = document_->project().contingency;
    if (!stored || planner_->currentText().isEmpty()) return nullptr;
    return stored->treeOf(planner_->currentText().toStdString());
}

void ContingencyMapView::refresh() {
    const ContingencyTree* tree = shownTree();
    QString banner;
    if (!document_->project().design)
        banner = tr("No planner comparison in the project: the contingency tree branches from its plans.");
    else if (document_->project().contingency && !document_->contingencyIsCurrent())
        banner =
            tr("Stale: the stored contingency trees were planned from another design or other inputs (airframe, "
               "mission, planner); Compute again. Tree-mode flights do not use them.");
    else if (!tree && planner_->count() > 0)
        banner = tr("No contingency tree of %1 is stored: Compute plans one.").arg(planner_->currentText());
    banner_->setText(banner);
    banner_->setVisible(!banner.isEmpty());
    if (tree) {
        const auto& stored = document_->project().contingency;
        const auto it = std::find_if(stored->trees.begin(), stored->trees.end(),
                                     [&](const ContingencyTree& t) { return &t == tree; });
        const std::size_t i = static_cast<std::size_t>(it - stored->trees.begin());
        const QString source =
            i < stored->delaySources.size() ? QString::fromStdString(stored->delaySources[i]) : QString();
        summary_->setText(tr("%1 s grid, detection %2, expected delay %3 s%4; planned in %5 s%6")
                              .arg(tree->settings.step_s, 0, 'g', 4)
                              .arg(QString::fromStdString(tree->settings.detection))
                              .arg(tree->settings.detectionDelay_s, 0, 'g', 3)
                              .arg(source.isEmpty() ? QString() : QStringLiteral(" (") + source + QStringLiteral(")"))
                              .arg(tree->wallTime_s, 0, 'f', 1)
                              .arg(stored->createdAt.empty()
                                       ? QString()
                                       : tr(", %1").arg(QString::fromStdString(stored->createdAt))));
        // The form shows what the tree was planned with, so Compute plans it again alike.
        if (tree != formShows_) {
            formShows_ = tree;
            step_->setValue(tree->settings.step_s);
            const bool designModes = document_->project().design && tree->faults == document_->project().design->modes;
            modes_->setText(designModes ? QString() : QString::fromStdString(faultListText(tree->faults)));
        }
    } else {
        summary_->clear();
    }
    summary_->setVisible(tree != nullptr);
    clearBranch_->setEnabled(document_->shownBranchCell() != nullptr);
    // Rows of at least 14 px, so a tree of many modes scrolls the dock rather than squashing them.
    const int lines = canvas_->fontMetrics().height();
    canvas_->setMinimumHeight(std::max(160, (tree ? static_cast<int>(tree->modes.size()) : 1) * 14 + 5 * lines + 40));
    canvas_->update();
}

std::optional<ContingencyMapView::Request> ContingencyMapView::buildRequest(QString* message) const {
    const auto fail = [&](const QString& text) -> std::optional<Request> {
        if (message) *message = text;
        return std::nullopt;
    };
    const Project& project = document_->project();
    if (!project.design) return fail(tr("No planner comparison in the project: run one in the Planner dock first."));
    if (!project.mission)
        return fail(
            tr("mission: the project has no mission block (contingency branches from the plans of the "
               "project's own mission)"));
    const QString planner = planner_->currentText();
    const planning::PlannerRun* run = planning::findComparisonRun(project.design->result, planner.toStdString());
    if (!run || !run->plan.trajectory) return fail(tr("plan: no planner '%1' with a plan in the design").arg(planner));
    Request r;
    r.project = project;
    r.request.planners = {run->name};
    r.request.tree.step_s = step_->value();
    const QString modes = modes_->text().trimmed();
    if (!modes.isEmpty()) {
        try {
            r.request.modes = parseFaultList(modes.toStdString(), project.airframe.rotorCount());
        } catch (const std::exception& e) {
            return fail(tr("modes: %1").arg(QString::fromStdString(e.what())));
        }
        for (const FaultCase& f : *r.request.modes)
            if (f.order() == 0)
                return fail(tr("modes: %1 names no failed rotor").arg(QString::fromStdString(f.name())));
    }
    try {
        planning::validateContingencySettings(r.request.tree, "contingency");
    } catch (const std::exception& e) {
        return fail(QString::fromStdString(e.what()));
    }
    return r;
}

bool ContingencyMapView::compute() {
    QString error;
    const std::optional<Request> r = buildRequest(&error);
    if (!r) {
        showMessage(error);
        return false;
    }
    showMessage({});
    submitted_ = r->project;
    runningPlanner_ = planner_->currentText();
    progress_->setValue(0);
    setStage(tr("Planning %1: starting").arg(runningPlanner_));
    const Request request = *r;
    job_->submit(
        [request](ProgressSink& progress) {
            return planContingency(request.project, *request.project.design, request.request, &progress);
        },
        true);
    return true;
}

void ContingencyMapView::computeFor(const QString& planner, const std::vector<FaultCase>& needed) {
    const int i = planner_->findText(planner);
    if (i >= 0) planner_->setCurrentIndex(i);
    // The form's modes (empty: the design's), with the needed ones added when they are not among them.
    std::vector<FaultCase> modes;
    const QString text = modes_->text().trimmed();
    try {
        if (!text.isEmpty())
            modes = parseFaultList(text.toStdString(), document_->airframe().rotorCount());
        else if (document_->project().design)
            modes = document_->project().design->modes;
    } catch (const std::exception&) {
        modes.clear();  // compute() names the bad list
    }
    bool added = false;
    for (const FaultCase& f : needed)
        if (std::find(modes.begin(), modes.end(), f) == modes.end()) {
            modes.push_back(f);
            added = true;
        }
    if (added) modes_->setText(QString::fromStdString(faultListText(modes)));
    compute();
}

void ContingencyMapView::cancel() {
    if (!job_->isBusy()) return;
    job_->cancel();
    setStage(tr("Cancelled; the stored trees are kept."));
    emit computeFinished(false);
}

std::shared_ptr<const StoredContingency> ContingencyMapView::mergedStore(const Project& project,
                                                                         const ContingencyResult& computed) {
    StoredContingency s;
    // The current store's other plans are kept; a stale store is replaced whole.
    if (project.contingency && contingencyIsCurrent(project))
        for (std::size_t i = 0; i < project.contingency->trees.size(); ++i) {
            const ContingencyTree& t = project.contingency->trees[i];
            if (std::any_of(computed.trees.begin(), computed.trees.end(),
                            [&](const ContingencyTree& c) { return c.planner == t.planner; }))
                continue;
            s.trees.push_back(t);
            s.delaySources.push_back(i < project.contingency->delaySources.size() ? project.contingency->delaySources[i]
                                                                                  : std::string());
        }
    for (std::size_t i = 0; i < computed.trees.size(); ++i) {
        s.trees.push_back(computed.trees[i]);
        s.delaySources.push_back(i < computed.delays.size() ? computed.delays[i].how : std::string());
    }
    s.inputs = contingencyInputsJson(project);
    const std::time_t now = std::time(nullptr);
    char stamp[32];
    std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
    s.createdAt = stamp;
    return std::make_shared<const StoredContingency>(std::move(s));
}

void ContingencyMapView::onFinished(const studio::JobOutcome<ContingencyResult>& outcome) {
    if (!outcome.error.isEmpty()) {
        showMessage(tr("The contingency tree failed: %1").arg(outcome.error));
        setStage(tr("Failed; the stored trees are kept."));
        emit computeFinished(false);
        return;
    }
    // A tree planned from other inputs than the project's now would be stale the moment it is stored.
    if (contingencyInputsJson(submitted_) != contingencyInputsJson(document_->project())) {
        showMessage(
            tr("The design or its inputs changed while the tree was planned: it was not stored. Compute "
               "again."));
        setStage({});
        emit computeFinished(false);
        return;
    }
    const std::shared_ptr<const StoredContingency> stored = mergedStore(document_->project(), *outcome.value);
    const QString m = document_->setContingency(stored, tr("Contingency tree of %1").arg(runningPlanner_)).message();
    if (!m.isEmpty()) {
        showMessage(m);
        emit computeFinished(false);
        return;
    }
    progress_->setValue(1000);
    const ContingencyTree& t = outcome.value->trees.front();
    setStage(tr("Done in %1 s: %2 cells, continue %3, stop %4, none %5")
                 .arg(outcome.elapsed_ms / 1000, 0, 'f', 1)
                 .arg(t.cells.size())
                 .arg(t.count(BranchKind::Continue))
                 .arg(t.count(BranchKind::Stop))
                 .arg(t.count(BranchKind::None)));
    emit computeFinished(true);
}

QPoint ContingencyMapView::cellCentre(int index) const {
    const ContingencyTree* tree = shownTree();
    if (!tree || index < 0 || index >= static_cast<int>(tree->cells.size())) return {-1, -1};
    const MapGeometry g = layoutContingencyMap(canvas_->area(), *tree, canvas_->fontMetrics());
    return g.cellRect(tree->cells[static_cast<std::size_t>(index)]).center().toPoint();
}

int ContingencyMapView::cellAt(const QPoint& pos) const {
    const ContingencyTree* tree = shownTree();
    if (!tree) return -1;
    const MapGeometry g = layoutContingencyMap(canvas_->area(), *tree, canvas_->fontMetrics());
    for (std::size_t i = 0; i < tree->cells.size(); ++i)
        if (g.cellRect(tree->cells[i]).contains(pos)) return static_cast<int>(i);
    return -1;
}

QString ContingencyMapView::cellToolTip(int index) const {
    const ContingencyTree* tree = shownTree();
    if (!tree || index < 0 || index >= static_cast<int>(tree->cells.size())) return {};
    return contingencyTooltip(*tree, tree->cells[static_cast<std::size_t>(index)]);
}

void ContingencyMapView::onCellClicked(const QPoint& pos) {
    const int cell = cellAt(pos);
    const ContingencyTree* tree = shownTree();
    if (cell < 0 || !tree) return;
    const ContingencyCell& c = tree->cells[static_cast<std::size_t>(cell)];
    if (!c.branch.exists()) {
        showMessage(tr("%1 at %2 s has no branch: %3")
                        .arg(QString::fromStdString(tree->modes[static_cast<std::size_t>(c.mode)]))
                        .arg(c.faultTime_s, 0, 'f', 2)
                        .arg(QString::fromStdString(c.branch.reason)));
        return;
    }
    showMessage({});
    document_->setSelectedPlanner(planner_->currentText());
    // The fault of the cell everywhere (the path view's vehicle shows its failed rotors).
    document_->setCurrentFault(tree->faults[static_cast<std::size_t>(c.mode)]);
    document_->setShownBranch(planner_->currentText(), cell);
    document_->setCurrentTime(c.detectionTime_s);
}

}  // namespace mavrisk::widgets
