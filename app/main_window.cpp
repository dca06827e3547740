#include "app/main_window.h"

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QCloseEvent>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDir>
#include <QDockWidget>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QInputDialog>
#include <QLabel>
#include <QMenuBar>
#include <QProgressBar>
#include <QScreen>
#include <QScrollArea>
#include <QScrollBar>
#include <QSettings>
#include <QStandardPaths>
#include <QStatusBar>
#include <QStyle>
#include <QTabBar>
#include <QTableView>
#include <QTextBlock>
#include <QTextBrowser>
#include <QTextCursor>
#include <QTextDocument>
#include <QTimer>
#include <QToolBar>
#include <QToolButton>
#include <QUndoView>
#include <QVBoxLayout>

#include "core/base/errors.h"
#include "report/report.h"
#include "studio/autosave.h"
#include "studio/background_job.h"
#include "studio/document.h"
#include "studio/messages.h"
#include "widgets/airframe/admissible_set_view.h"
#include "widgets/airframe/airframe_dialogs.h"
#include "widgets/airframe/fault_audit_panel.h"
#include "widgets/airframe/fault_matrix_view.h"
#include "widgets/airframe/geometry_optimiser_panel.h"
#include "widgets/airframe/hover_section_view.h"
#include "widgets/airframe/layout_search_panel.h"
#include "widgets/airframe/rotor_editor.h"
#include "widgets/airframe/rotor_layout_view.h"
#include "widgets/common/number_text.h"
#include "widgets/common/version_info.h"
#include "widgets/common/vtk_view.h"
#include "widgets/common/welcome_panel.h"
#include "widgets/common/wheel_guard.h"
#include "widgets/mission/campaign_panel.h"
#include "widgets/mission/contingency_map_view.h"
#include "widgets/mission/mission_editor.h"
#include "widgets/mission/path_view.h"
#include "widgets/mission/planner_panel.h"
#include "widgets/mission/readiness_map_view.h"
#include "widgets/mission/simulation_panel.h"

// The resources live in a static library: register them explicitly (outside any namespace).
static void initStudioResources() { Q_INIT_RESOURCE(studio); }

namespace mavrisk::app {

namespace {
constexpr int kMaxRecentFiles = 8;
const char* kRecentKey = "recentFiles";
const char* kGeometryKey = "mainWindow/geometry";
const char* kStateKey = "mainWindow/state";
const char* kWelcomeDismissedKey = "welcome/dismissed";

// A tall dock's contents scroll vertically when the dock is lower than their minimum height, so the
// docks tabbed under the rotor editor do not push the window past a 1280 x 800 screen (their
// minimum heights were up to 519 px). The width is not scrolled: the area is as wide as the contents
// need, so no column of a table or a plot's axis is hidden at the right.
class DockScrollArea : public QScrollArea {
public:
    explicit DockScrollArea(QWidget* contents) {
        setObjectName(QStringLiteral("dockScroll"));
        setWidget(contents);
        // Sized here, not by QScrollArea's resizable mode: that gives contents with a word-wrapped label
        // their height-for-width, the preferred height (the simulation panel became 1504 px high).
        setWidgetResizable(false);
        setFrameShape(QFrame::NoFrame);
        setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
        contents->installEventFilter(this);
    }
    QSize minimumSizeHint() const override {
        const QSize inner = contentsMinimum();
        return QSize(inner.width() + verticalScrollBar()->sizeHint().width(), std::min(inner.height(), kMinHeight));
    }
    QSize sizeHint() const override {
        const QSize inner = widget()->sizeHint().expandedTo(contentsMinimum());
        return QSize(inner.width() + verticalScrollBar()->sizeHint().width(), inner.height());
    }
    // Lower than this the dock is not worth showing; above it, nothing is cut: the contents scroll.
    static constexpr int kMinHeight = 150;

protected:
    void resizeEvent(QResizeEvent* e) override {
        QScrollArea::resizeEvent(e);
        fitContents();
    }
    bool eventFilter(QObject* o, QEvent* e) override {
        if (o == widget() && e->type() == QEvent::LayoutRequest) {  // the contents' minimum may have changed
            updateGeometry();
            fitContents();
        }
        return QScrollArea::eventFilter(o, e);
    }

private:
    QSize contentsMinimum() const { return widget()->minimumSizeHint().expandedTo(widget()->minimumSize()); }
    // The viewport's width (less the scroll bar when the contents need it) and at least their minimum height.
    void fitContents() {
        const QSize room = maximumViewportSize(), min = contentsMinimum();
        const int w =
            min.height() > room.height() ? room.width() - verticalScrollBar()->sizeHint().width() : room.width();
        const QSize size(std::max(w, min.width()), std::max(room.height(), min.height()));
        if (widget()->size() != size) widget()->resize(size);
    }
};
}  // namespace

MainWindow::MainWindow(const QString& projectsDir, QWidget* parent)
    : QMainWindow(parent), projectsDir_(projectsDir), document_(new studio::Document(this)) {
    initStudioResources();
    widgets::WheelGuard::install();
    setWindowIcon(QIcon(QStringLiteral(":/icons/mavrisk.svg")));
    rotorEditor_ = new widgets::RotorEditor(document_);
    // The first-run welcome above the editor, until it is dismissed.
    auto* central = new QWidget;
    auto* centralLayout = new QVBoxLayout(central);
    centralLayout->setContentsMargins(0, 0, 0, 0);
    centralLayout->setSpacing(0);
    welcome_ = new widgets::WelcomePanel;
    welcome_->setVisible(!QSettings().value(kWelcomeDismissedKey, false).toBool());
    connect(welcome_, &widgets::WelcomePanel::userGuideRequested, this, [this] { showUserGuide(); });
    connect(welcome_, &widgets::WelcomePanel::dismissed, this,
            [] { QSettings().setValue(kWelcomeDismissedKey, true); });
    centralLayout->addWidget(welcome_);
    centralLayout->addWidget(rotorEditor_, 1);
    setCentralWidget(central);
    createDocks();
    createActions();

    statusSummary_ = new QLabel;
    statusSummary_->setObjectName("statusSummary");
    statusAnalysis_ = new QLabel;
    // The summary is a normal status-bar widget: a message (report written, edit refused) takes its
    // place for a while. As a permanent widget with stretch it left the messages no room at all.
    statusBar()->addWidget(statusSummary_, 1);
    statusBar()->addPermanentWidget(statusAnalysis_);
    // Report export runs in a background job: its progress and Cancel sit in the status bar.
    reportProgress_ = new QProgressBar;
    reportProgress_->setObjectName("reportProgress");
    reportProgress_->setRange(0, 1000);
    reportProgress_->setMaximumWidth(160);
    reportProgress_->setFormat(tr("report %p %"));
    reportProgress_->hide();
    cancelReport_ = new QToolButton;
    cancelReport_->setObjectName("cancelReport");
    cancelReport_->setText(tr("Cancel report"));
    cancelReport_->hide();
    statusBar()->addPermanentWidget(reportProgress_);
    statusBar()->addPermanentWidget(cancelReport_);
    reportJob_ = new studio::BackgroundJob<QString>(this);
    connect(cancelReport_, &QToolButton::clicked, this, &MainWindow::cancelReport);
    connect(reportJob_, &studio::JobSignals::progressChanged, this, [this](double fraction, const QString& stage) {
        reportProgress_->setValue(static_cast<int>(std::lround(1000 * fraction)));
        reportProgress_->setToolTip(tr("Report: %1").arg(stage));
    });
    connect(reportJob_, &studio::JobSignals::busyChanged, this, [this](bool busy) {
        reportProgress_->setVisible(busy);
        cancelReport_->setVisible(busy);
        reportProgress_->setValue(0);
    });
    reportJob_->setOnFinished([this](const studio::JobOutcome<QString>& outcome) {
        if (!outcome.error.isEmpty()) {
            showMessage(QMessageBox::Critical, tr("Report failed"), outcome.error);
            emit reportFinished(false, outcome.error);
            return;
        }
        const QString message =
            tr("Report written to %1 (%2 s)").arg(*outcome.value).arg(outcome.elapsed_ms / 1000, 0, 'f', 1);
        lastMessage_ = message;
        statusBar()->showMessage(message, 15000);
        emit reportFinished(true, *outcome.value);
    });

    connect(document_, &studio::Document::projectChanged, this, &MainWindow::updateTitle);
    connect(document_, &studio::Document::projectChanged, this, &MainWindow::updateStatus);
    connect(document_, &studio::Document::filePathChanged, this, &MainWindow::updateTitle);
    connect(document_, &studio::Document::modifiedChanged, this, &MainWindow::updateTitle);
    connect(document_, &studio::Document::faultTableUpdated, this, &MainWindow::updateStatus);
    connect(document_, &studio::Document::currentFaultChanged, this, &MainWindow::updateStatus);
    connect(document_, &studio::Document::analysisBusyChanged, this,
            [this](bool busy) { statusAnalysis_->setText(busy ? tr("analysing…") : tr("analysis up to date")); });
    connect(document_, &studio::Document::analysisFailed, this,
            [this](const QString& m) { statusBar()->showMessage(tr("Analysis failed: %1").arg(m), 10000); });
    // A refused edit is shown where it was typed (the panel's red line) and in the status bar, never in
    // a dialog: the value simply is not taken, whichever check refused it.
    connect(document_, &studio::Document::editRejected, this, [this](const studio::EditError& e) {
        lastMessage_ = e.message;
        statusBar()->showMessage(tr("Refused: %1").arg(e.message), 15000);
    });
    connect(faultMatrix_, &widgets::FaultMatrixView::exportFailed, this,
            [this](const QString& m) { showMessage(QMessageBox::Critical, tr("Export failed"), m); });

    autosave_ = new studio::Autosave(document_, this);
    connect(autosave_, &studio::Autosave::failed, this,
            [this](const QString& m) { statusBar()->showMessage(m, 10000); });

    QSettings settings;
    resize(initialWindowSize());
    restoreGeometry(settings.value(kGeometryKey).toByteArray());
    restoreState(settings.value(kStateKey).toByteArray());
    showWholeTabTexts();
    rebuildRecentMenu();
    updateTitle();
    updateStatus();
}

MainWindow::~MainWindow() = default;

QSize MainWindow::initialWindowSize() const {
    // 1600 x 1000 where the screen has room, else the screen's free area less the window frame (a
    // title bar and borders; 1280 x 800 gave a 1280 x 838 window that ran off the screen).
    const QScreen* s = screen() ? screen() : QGuiApplication::primaryScreen();
    if (!s) return {1280, 760};
    const QSize free = s->availableGeometry().size() - QSize(16, 48);
    return QSize(std::min(1600, free.width()), std::min(1000, free.height())).expandedTo(QSize(800, 560));
}

QDockWidget* MainWindow::dock(const QString& objectName) const { return findChild<QDockWidget*>(objectName); }

void MainWindow::resetLayout() {
    welcome_->setVisible(!QSettings().value(kWelcomeDismissedKey, false).toBool());
    centralWidget()->show();
    arrangeDocks();
}

void MainWindow::arrangeDocks() {
    // Re-docking shows every dock side by side for a moment, which can grow the window past the
    // screen; the window keeps the size it had.
    const QSize windowSize = size();
    for (QDockWidget* d : findChildren<QDockWidget*>()) {
        d->setFloating(false);
        d->show();
    }
    QDockWidget *set3d = dock(QStringLiteral("admissibleSetDock")), *hover = dock(QStringLiteral("hoverSectionDock")),
                *faults = dock(QStringLiteral("faultMatrixDock"));
    // The set views take the full height on the right; the fault matrix sits under the editor.
    setCorner(Qt::BottomRightCorner, Qt::RightDockWidgetArea);
    setCorner(Qt::TopRightCorner, Qt::RightDockWidgetArea);
    addDockWidget(Qt::RightDockWidgetArea, set3d);
    addDockWidget(Qt::BottomDockWidgetArea, faults);
    splitDockWidget(set3d, hover, Qt::Vertical);
    arrangeMissionDocks();
    hover->raise();
    set3d->raise();
    faults->raise();
    resize(windowSize);
    // Right column ~36 % of the width, fault matrix ~40 % of the height.
    resizeDocks({set3d}, {width() * 9 / 25}, Qt::Horizontal);
    resizeDocks({set3d, hover}, {height() / 2, height() / 2}, Qt::Vertical);
    resizeDocks({faults}, {height() * 2 / 5}, Qt::Vertical);
}

void MainWindow::showMissionLayout() {
    // The mission docks need the height; the welcome (its second step is this layout) steps aside
    // until the design layout.
    welcome_->hide();
    // The rotor editor steps aside too (F6 brings it back): beside its minimum height, the planner's
    // settings had a box some 60 px high at 1280 x 800, the bottom docks take the window's height.
    centralWidget()->hide();
    arrangeDocks();
    // The 3D path is in front on the right.
    QDockWidget* planner = dock(QStringLiteral("plannerDock"));
    planner->raise();
    dock(QStringLiteral("pathDock"))->raise();
}

void MainWindow::showEvent(QShowEvent* e) {
    QMainWindow::showEvent(e);
    if (!layoutApplied_) {
        layoutApplied_ = true;
        // Without a saved layout, size the docks once the window has its real size.
        if (!QSettings().contains(kStateKey)) QTimer::singleShot(0, this, &MainWindow::resetLayout);
    }
    // QStatusBar hides the summary for a message only if the summary is visible then: a message
    // shown before the window was ("Opened ..." at start-up) was drawn over it. Show it again
    // (showMessage ignores an unchanged message, hence the clear).
    const QString message = statusBar()->currentMessage();
    if (!message.isEmpty() && statusSummary_->isVisible()) {
        statusBar()->clearMessage();
        statusBar()->showMessage(message, 5000);
    }
}

QString MainWindow::defaultProjectPath() const {
    return QDir(projectsDir_).filePath(QStringLiteral("octo-ppnnppnn.json"));
}

void MainWindow::createDocks() {
    setDockOptions(AnimatedDocks | AllowTabbedDocks | AllowNestedDocks);
    auto makeDock = [this](const QString& title, const QString& name, QWidget* w, Qt::DockWidgetArea area,
                           bool scrolled = false) {
        auto* d = new QDockWidget(title, this);
        d->setObjectName(name);
        d->setWidget(scrolled ? new DockScrollArea(w) : w);
        d->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetClosable |
                       QDockWidget::DockWidgetFloatable);
        addDockWidget(area, d);
        // Docks dragged into a new tab group get a new tab bar: keep its tab texts whole too.
        connect(d, &QDockWidget::dockLocationChanged, this,
                [this] { QTimer::singleShot(0, this, &MainWindow::showWholeTabTexts); });
        return d;
    };
    faultMatrix_ = new widgets::FaultMatrixView(document_);
    setView_ = new widgets::AdmissibleSetView(document_);
    hoverView_ = new widgets::HoverSectionView(document_);
    undoView_ = new QUndoView(document_->undoStack());
    undoView_->setEmptyLabel(tr("<opened project>"));
    undoView_->setCleanIcon(style()->standardIcon(QStyle::SP_DialogSaveButton));  // marks the saved state
    undoView_->setToolTip(tr("Every edit of the project; click an entry to go back to that state"));
    QDockWidget* set3d = makeDock(tr("Admissible set (%1)").arg(setView_->sectionName()),
                                  QStringLiteral("admissibleSetDock"), setView_, Qt::RightDockWidgetArea);
    // The title names the section shown (T = 30 N once another coordinate is fixed).
    connect(setView_, &widgets::AdmissibleSetView::sectionChanged, set3d,
            [set3d](const QString& name) { set3d->setWindowTitle(tr("Admissible set (%1)").arg(name)); });
    QDockWidget* hover = makeDock(tr("Hover section (T = m g)"), QStringLiteral("hoverSectionDock"), hoverView_,
                                  Qt::RightDockWidgetArea);
    QDockWidget* faults =
        makeDock(tr("Fault matrix"), QStringLiteral("faultMatrixDock"), faultMatrix_, Qt::BottomDockWidgetArea);
    QDockWidget* undo =
        makeDock(tr("Undo history"), QStringLiteral("undoHistoryDock"), undoView_, Qt::RightDockWidgetArea);
    faultAuditPanel_ = new widgets::FaultAuditPanel(document_);
    makeDock(tr("Fault audit"), QStringLiteral("faultAuditDock"), faultAuditPanel_, Qt::BottomDockWidgetArea);
    layoutSearchPanel_ = new widgets::LayoutSearchPanel(document_);
    makeDock(tr("Layout search"), QStringLiteral("layoutSearchDock"), layoutSearchPanel_, Qt::BottomDockWidgetArea,
             true);
    geometryOptimiserPanel_ = new widgets::GeometryOptimiserPanel(document_);
    makeDock(tr("Optimise"), QStringLiteral("geometryOptimiserDock"), geometryOptimiserPanel_, Qt::BottomDockWidgetArea,
             true);
    // The optimum over the current layout in the rotor editor, until applied or the airframe is edited.
    connect(geometryOptimiserPanel_, &widgets::GeometryOptimiserPanel::previewChanged, this,
            [this] { rotorEditor_->layoutView()->setPreview(geometryOptimiserPanel_->previewAirframe()); });
    missionEditor_ = new widgets::MissionEditor(document_);
    plannerPanel_ = new widgets::PlannerPanel(document_);
    pathView_ = new widgets::PathView(document_);
    readinessMap_ = new widgets::ReadinessMapView(document_);
    simulationPanel_ = new widgets::SimulationPanel(document_);
    makeDock(tr("Mission"), QStringLiteral("missionDock"), missionEditor_, Qt::BottomDockWidgetArea, true);
    makeDock(tr("Planners"), QStringLiteral("plannerDock"), plannerPanel_, Qt::BottomDockWidgetArea, true);
    makeDock(tr("Readiness"), QStringLiteral("readinessDock"), readinessMap_, Qt::BottomDockWidgetArea);
    contingencyMap_ = new widgets::ContingencyMapView(document_);
    makeDock(tr("Contingency"), QStringLiteral("contingencyDock"), contingencyMap_, Qt::BottomDockWidgetArea);
    // Tree-mode flights need the plan's tree: the Simulation dock asks, the map computes it in view.
    connect(simulationPanel_, &widgets::SimulationPanel::treeRequested, this,
            [this](const QString& planner, const std::vector<FaultCase>& modes) {
                dock(QStringLiteral("contingencyDock"))->raise();
                contingencyMap_->computeFor(planner, modes);
            });
    // A clicked branch is drawn in the 3D path view: show it.
    connect(document_, &studio::Document::shownBranchChanged, this, [this] {
        if (document_->shownBranchCell()) dock(QStringLiteral("pathDock"))->raise();
    });
    makeDock(tr("Simulation"), QStringLiteral("simulationDock"), simulationPanel_, Qt::BottomDockWidgetArea, true);
    campaignPanel_ = new widgets::CampaignPanel(document_);
    connect(campaignPanel_, &widgets::CampaignPanel::userGuideRequested, this,
            [this](const QString& section) { showUserGuide(section); });
    connect(readinessMap_, &widgets::ReadinessMapView::userGuideRequested, this,
            [this](const QString& section) { showUserGuide(section); });
    makeDock(tr("Campaign"), QStringLiteral("campaignDock"), campaignPanel_, Qt::BottomDockWidgetArea, true);
    // A clicked campaign cell is flown into the Document's simulation: show it. Its fault events are the
    // run's (drawn on its plots), not an edit of the project's simulation block, which would make the
    // campaign stale and add an undo step for a look.
    connect(campaignPanel_, &widgets::CampaignPanel::caseFlown, this,
            [this] { dock(QStringLiteral("simulationDock"))->raise(); });
    makeDock(tr("3D path"), QStringLiteral("pathDock"), pathView_, Qt::RightDockWidgetArea);
    setCorner(Qt::BottomRightCorner, Qt::RightDockWidgetArea);
    setCorner(Qt::TopRightCorner, Qt::RightDockWidgetArea);
    splitDockWidget(set3d, hover, Qt::Vertical);
    arrangeMissionDocks();
    hover->raise();
    set3d->raise();
    faults->raise();
    Q_UNUSED(undo);
}

void MainWindow::arrangeMissionDocks() {
    // Bottom: fault matrix | fault audit | layout search | optimise geometry | mission | planner comparison |
    // readiness | contingency | simulation | campaign as tabs; right: the 3D path beside the admissible set, the undo
    // history beside the hover section.
    QDockWidget* faults = dock(QStringLiteral("faultMatrixDock"));
    for (const char* name : {"faultAuditDock", "layoutSearchDock", "geometryOptimiserDock", "missionDock",
                             "plannerDock", "readinessDock", "contingencyDock", "simulationDock", "campaignDock"})
        tabifyDockWidget(faults, dock(QString::fromLatin1(name)));
    tabifyDockWidget(dock(QStringLiteral("admissibleSetDock")), dock(QStringLiteral("pathDock")));
    tabifyDockWidget(dock(QStringLiteral("hoverSectionDock")), dock(QStringLiteral("undoHistoryDock")));
    showWholeTabTexts();
}

void MainWindow::showWholeTabTexts() {
    // Qt's dock tab bars elide their texts ("Simulat…", "Campa…") when the group is narrow: whole texts,
    // with scroll arrows where they do not fit (1280 x 800).
    for (QTabBar* bar : findChildren<QTabBar*>(Qt::FindDirectChildrenOnly)) {
        bar->setElideMode(Qt::ElideNone);
        bar->setUsesScrollButtons(true);
    }
}

void MainWindow::createActions() {
    QStyle* st = style();
    QMenu* file = menuBar()->addMenu(tr("&File"));
    QToolBar* bar = addToolBar(tr("Main"));
    bar->setObjectName(QStringLiteral("mainToolBar"));

    QMenu* presets = file->addMenu(tr("&New from preset"));
    presets->setToolTipsVisible(true);
    for (const Preset& p : paperPresets()) {
        QAction* a = presets->addAction(QString::fromStdString(p.description));
        const QString id = QString::fromStdString(p.id);
        a->setToolTip(
            tr("%1 rotors, arm %2 m, mass %3 kg").arg(p.spec.rotorCount).arg(p.spec.armLength_m).arg(p.spec.mass_kg));
        connect(a, &QAction::triggered, this, [this, id] { newFromPreset(id); });
    }
    QAction* newAction = new QAction(st->standardIcon(QStyle::SP_FileIcon), tr("&New from preset…"), this);
    newAction->setShortcut(QKeySequence::New);
    newAction->setToolTip(tr("New project from one of the paper's airframes (Ctrl+N)"));
    connect(newAction, &QAction::triggered, this, [this] {
        QStringList names;
        for (const Preset& p : paperPresets()) names << QString::fromStdString(p.description);
        bool ok = false;
        const QString chosen =
            QInputDialog::getItem(this, tr("New from preset"), tr("Airframe:"), names, 0, false, &ok);
        if (ok) newFromPreset(QString::fromStdString(paperPresets().at(names.indexOf(chosen)).id));
    });
    file->insertAction(presets->menuAction(), newAction);

    QAction* open = file->addAction(st->standardIcon(QStyle::SP_DialogOpenButton), tr("&Open…"), this, [this] {
        if (!maybeSave()) return;
        const QString path =
            QFileDialog::getOpenFileName(this, tr("Open project"), projectsDir_, tr("Projects (*.json)"));
        if (!path.isEmpty()) openProject(path);
    });
    open->setShortcut(QKeySequence::Open);
    recentMenu_ = file->addMenu(tr("Open &recent"));
    QAction* saveAction =
        file->addAction(st->standardIcon(QStyle::SP_DialogSaveButton), tr("&Save"), this, [this] { save(); });
    saveAction->setShortcut(QKeySequence::Save);
    QAction* saveAsAction = file->addAction(tr("Save &as…"), this, [this] {
        const QString path = QFileDialog::getSaveFileName(
            this, tr("Save project as"),
            document_->filePath().isEmpty() ? QDir(defaultSaveDirectory()).filePath(document_->displayName() + ".json")
                                            : document_->filePath(),
            tr("Projects (*.json)"));
        if (!path.isEmpty()) saveAs(path);
    });
    // QKeySequence::SaveAs is empty on some desktops (KDE, X11 without a theme): the guide's Ctrl+Shift+S.
    saveAsAction->setShortcut(QKeySequence(tr("Ctrl+Shift+S")));
    file->addSeparator();
    QMenu* exportMenu = file->addMenu(tr("&Export"));
    exportMenu->addAction(tr("Fault table as CSV…"), this, [this] { chooseExport("csv", tr("CSV (*.csv)"), "csv"); })
        ->setShortcut(QKeySequence(tr("Ctrl+Shift+E")));
    exportMenu->addAction(tr("Rotor layout as PNG…"), this,
                          [this] { chooseExport("layout", tr("PNG (*.png)"), "png"); });
    exportMenu->addAction(tr("3D admissible set as PNG…"), this,
                          [this] { chooseExport("3d", tr("PNG (*.png)"), "png"); });
    exportMenu->addAction(tr("Hover section as PNG…"), this,
                          [this] { chooseExport("hover", tr("PNG (*.png)"), "png"); });
    exportMenu->addAction(tr("Main window as PNG…"), this,
                          [this] { chooseExport("window", tr("PNG (*.png)"), "png"); });
    exportMenu->addAction(tr("Sets for ParaView (.vtp)…"), this,
                          [this] { chooseExport("vtp", tr("VTK poly data (*.vtp)"), "vtp"); });
    exportMenu->addAction(tr("Sets as Wavefront OBJ…"), this,
                          [this] { chooseExport("obj", tr("OBJ (*.obj)"), "obj"); });
    exportMenu->addSeparator();
    exportMenu
        ->addAction(tr("Report (PDF or HTML)…"), this,
                    [this] {
                        const QString base = QDir(QFileInfo(document_->filePath()).absolutePath())
                                                 .filePath(document_->displayName() + QStringLiteral("-report.pdf"));
                        const QString path = QFileDialog::getSaveFileName(this, tr("Export report"), base,
                                                                          tr("PDF (*.pdf);;HTML (*.html)"));
                        if (!path.isEmpty()) exportReport(path);
                    })
        ->setShortcut(QKeySequence(tr("Ctrl+Shift+R")));
    QToolButton* exportButton = new QToolButton;
    exportButton->setText(tr("Export"));
    exportButton->setToolTip(tr("Export the fault table (CSV), the views (PNG) or the sets (.vtp/.obj)"));
    exportButton->setMenu(exportMenu);
    exportButton->setPopupMode(QToolButton::InstantPopup);
    file->addSeparator();
    file->addAction(tr("&Quit"), this, &QWidget::close)->setShortcut(QKeySequence::Quit);

    QMenu* edit = menuBar()->addMenu(tr("&Edit"));
    QAction* undo = document_->undoStack()->createUndoAction(this, tr("&Undo"));
    undo->setShortcut(QKeySequence::Undo);
    undo->setIcon(st->standardIcon(QStyle::SP_ArrowBack));
    QAction* redo = document_->undoStack()->createRedoAction(this, tr("&Redo"));
    redo->setShortcuts({QKeySequence::Redo, QKeySequence(tr("Ctrl+Y"))});
    redo->setIcon(st->standardIcon(QStyle::SP_ArrowForward));
    edit->addAction(undo);
    edit->addAction(redo);
    edit->addSeparator();
    edit->addAction(tr("Airframe &properties…"), this,
                    [this] {
                        widgets::AirframePropertiesDialog dialog(document_, this);
                        dialog.exec();
                    })
        ->setShortcut(QKeySequence(tr("Ctrl+E")));
    QAction* symmetric = rotorEditor_->symmetricFrameAction();
    symmetric->setShortcut(QKeySequence(tr("Ctrl+Shift+F")));
    edit->addAction(symmetric);
    rotorEditor_->addRotorAction()->setShortcut(QKeySequence(tr("Ctrl+Shift+A")));
    edit->addAction(rotorEditor_->addRotorAction());
    rotorEditor_->removeRotorAction()->setShortcut(QKeySequence::Delete);
    rotorEditor_->removeRotorAction()->setShortcutContext(Qt::WidgetWithChildrenShortcut);
    edit->addAction(rotorEditor_->removeRotorAction());

    QMenu* analysis = menuBar()->addMenu(tr("&Analysis"));
    for (int order = 1; order <= 3; ++order) {
        QAction* a = analysis->addAction(tr("Faults up to order %1").arg(order), this,
                                         [this, order] { document_->setMaxFaultOrder(order); });
        a->setShortcut(QKeySequence(QStringLiteral("Ctrl+%1").arg(order)));
    }
    analysis->addAction(tr("Show healthy case"), this, [this] { document_->setCurrentFault(FaultCase{}); })
        ->setShortcut(QKeySequence(tr("Ctrl+0")));
    // The wrench model is part of the project (its analysis block): choosing it is an undoable edit.
    analysis->addSeparator();
    QMenu* wrench = analysis->addMenu(tr("&Wrench model"));
    auto* wrenchGroup = new QActionGroup(this);
    wrench4d_ = wrench->addAction(tr("&4-D: [T, τx, τy, τz] (the paper's)"), this,
                                  [this] { document_->setWrenchModel(WrenchModel::Planar4D); });
    wrench6d_ = wrench->addAction(tr("&6-D: with the lateral forces Fx, Fy of tilted rotors"), this,
                                  [this] { document_->setWrenchModel(WrenchModel::Full6D); });
    for (QAction* a : {wrench4d_, wrench6d_}) {
        a->setCheckable(true);
        wrenchGroup->addAction(a);
    }
    wrench4d_->setToolTip(tr("Hover analysis of u = [T, τx, τy, τz] (eq. 31); lateral forces are left out"));
    wrench6d_->setToolTip(
        tr("Hover analysis of u = [T, τx, τy, τz, Fx, Fy] with Fx = Fy = 0 required "
           "(docs/wrench-6d.md); the same as 4-D on a planar frame"));
    auto syncWrench = [this] {
        (document_->wrenchModel() == WrenchModel::Full6D ? wrench6d_ : wrench4d_)->setChecked(true);
    };
    syncWrench();
    connect(document_, &studio::Document::wrenchModelChanged, this, syncWrench);

    viewMenu_ = menuBar()->addMenu(tr("&View"));
    for (QDockWidget* d : findChildren<QDockWidget*>()) viewMenu_->addAction(d->toggleViewAction());
    viewMenu_->addSeparator();
    viewMenu_->addAction(tr("Design layout (airframe, faults, sets)"), this, &MainWindow::resetLayout)
        ->setShortcut(QKeySequence(Qt::Key_F6));
    viewMenu_
        ->addAction(tr("Mission layout (planners, readiness, 3D path, simulation)"), this,
                    &MainWindow::showMissionLayout)
        ->setShortcut(QKeySequence(Qt::Key_F7));
    viewMenu_->addAction(tr("Reset 3D camera"), setView_, &widgets::AdmissibleSetView::resetCamera)
        ->setShortcut(QKeySequence(tr("Ctrl+R")));

    QMenu* help = menuBar()->addMenu(tr("&Help"));
    help->addAction(tr("&User guide"), this, [this] { showUserGuide(); })->setShortcut(QKeySequence::HelpContents);
    help->addAction(tr("&About MAV Risk Studio"), this, &MainWindow::showAbout);
    help->addAction(tr("About &Qt"), qApp, &QApplication::aboutQt);

    bar->addAction(newAction);
    bar->addAction(open);
    bar->addAction(saveAction);
    bar->addSeparator();
    bar->addAction(undo);
    bar->addAction(redo);
    bar->addSeparator();
    bar->addWidget(exportButton);
    for (QAction* a : {newAction, open, saveAction, saveAsAction, undo, redo})
        if (!a->shortcut().isEmpty() && !a->toolTip().contains(QLatin1Char('(')))
            a->setToolTip(QStringLiteral("%1 (%2)").arg(a->text().remove(QLatin1Char('&')), a->shortcut().toString()));
}

void MainWindow::updateTitle() {
    QString name = document_->displayName();
    if (!document_->filePath().isEmpty())
        name += QStringLiteral(" (%1)").arg(QFileInfo(document_->filePath()).fileName());
    setWindowTitle(QStringLiteral("%1[*] — MAV Risk Studio").arg(name));
    setWindowModified(document_->isModified());
}

void MainWindow::updateStatus() {
    const Airframe& a = document_->airframe();
    double maxThrust = 0;
    for (const Rotor& r : a.rotors) maxThrust += r.thrustCoefficient * r.omegaMax_radps * r.omegaMax_radps * r.capacity;
    QString text = tr("%1 · %2 rotors · m = %3 kg · hover thrust m g = %4 N · max thrust %5 N (T/W %6)")
                       .arg(QString::fromStdString(a.name))
                       .arg(a.rotorCount())
                       .arg(a.mass_kg, 0, 'f', 3)
                       .arg(a.hoverThrust_N(), 0, 'f', 2)
                       .arg(maxThrust, 0, 'f', 2)
                       .arg(a.hoverThrust_N() > 0 ? maxThrust / a.hoverThrust_N() : 0, 0, 'f', 2);
    const FaultCase& fault = document_->currentFault();
    if (const auto& t = document_->faultTable())
        for (const HoverAnalysis& h : t->table.cases)
            if (h.fault == fault) {
                text += tr(" · %1: %2, margin %3")
                            .arg(studio::faultCaseName(fault, document_->airframe()),
                                 QString::fromLatin1(hoverClassName(h.hoverClass)))
                            .arg(widgets::fixedNumber(h.margin, 4));
                break;
            }
    statusSummary_->setText(text);
    statusSummary_->setToolTip(
        tr("T/W: maximum thrust over weight; margin: signed distance of the hover wrench "
           "to the admissible-set boundary [N, N m mixed]"));
}

bool MainWindow::openProject(const QString& path) {
    if (QFileInfo(path).isDir()) {
        showMessage(QMessageBox::Critical, tr("Cannot open project"),
                    tr("%1: is a folder, not a project file").arg(path));
        return false;
    }
    try {
        document_->openFile(path);
    } catch (const Error& e) {
        showMessage(QMessageBox::Critical, tr("Cannot open project"), studio::humanMessage(e));
        return false;
    } catch (const std::exception& e) {  // anything else the loader meets (e.g. out of memory): a message
        showMessage(QMessageBox::Critical, tr("Cannot open project"),
                    tr("%1: cannot be read (%2)").arg(path, QString::fromStdString(e.what())));
        return false;
    }
    addRecentFile(document_->filePath());
    statusBar()->showMessage(tr("Opened %1").arg(path), 5000);
    return true;
}

QString MainWindow::defaultSaveDirectory() const {
    const QString documents = QStandardPaths::writableLocation(QStandardPaths::DocumentsLocation);
    return documents.isEmpty() ? QDir::homePath() : documents;
}

void MainWindow::newFromTemplate() {
    try {
        Project p = loadProject(std::filesystem::path(defaultProjectPath().toStdString()));
        document_->newProject(p);
        return;
    } catch (const std::exception&) {
        // A missing or unreadable bundled file (unusual install): the built-in preset instead.
    }
    const Preset* p = findPreset("octo-ppnnppnn");
    if (p) document_->newProject(projectFromPreset(*p));
}

bool MainWindow::offerRecovery() {
    for (const QString& file : studio::Autosave::staleFiles()) {
        studio::Recovery r;
        try {
            r = studio::Autosave::read(file);
        } catch (const std::exception& e) {
            // Keep it (renamed) for whoever wants to look at it, and stop offering it.
            QFile::rename(file, file + QStringLiteral(".unreadable"));
            showMessage(QMessageBox::Warning, tr("Recovery file unreadable"), QString::fromStdString(e.what()));
            continue;
        }
        const QString what = r.originalPath.isEmpty()
                                 ? tr("an untitled project (%1)").arg(QString::fromStdString(r.project.name))
                                 : r.originalPath;
        const QString text =
            tr("MAV Risk Studio did not close properly. Unsaved changes to %1, autosaved at %2, can be recovered.\n\n"
               "Recover them (Yes), discard them (No), or decide at the next start (Cancel)?")
                .arg(what, r.savedAt);
        const QMessageBox::StandardButton answer =
            askRecovery_
                ? askRecovery_(text)
                : QMessageBox::question(this, tr("Recover unsaved changes"), text,
                                        QMessageBox::Yes | QMessageBox::No | QMessageBox::Cancel, QMessageBox::Yes);
        if (answer == QMessageBox::Cancel) continue;
        if (answer == QMessageBox::Yes) {
            try {
                document_->recoverProject(r.project, r.originalPath);
            } catch (const std::exception& e) {
                showMessage(QMessageBox::Critical, tr("Cannot recover project"), QString::fromStdString(e.what()));
                continue;
            }
            // Ours now: written again under this process before the old file goes.
            const QString error = autosave_->writeNow();
            if (!error.isEmpty()) statusBar()->showMessage(error, 10000);
            QFile::remove(file);
            statusBar()->showMessage(tr("Recovered unsaved changes to %1").arg(what), 10000);
            return true;
        }
        QFile::remove(file);
    }
    return false;
}

bool MainWindow::save() {
    if (document_->filePath().isEmpty()) {
        const QString path = QFileDialog::getSaveFileName(
            this, tr("Save project"),
            QDir(defaultSaveDirectory()).filePath(document_->displayName() + QStringLiteral(".json")),
            tr("Projects (*.json)"));
        return !path.isEmpty() && saveAs(path);
    }
    return saveAs(document_->filePath());
}

bool MainWindow::saveAs(const QString& path) {
    try {
        document_->saveAs(path);
    } catch (const Error& e) {
        showMessage(QMessageBox::Critical, tr("Cannot save project"), QString::fromStdString(e.what()));
        return false;
    }
    addRecentFile(document_->filePath());
    statusBar()->showMessage(tr("Saved %1").arg(path), 5000);
    return true;
}

void MainWindow::newFromPreset(const QString& presetId) {
    if (!maybeSave()) return;
    const Preset* p = findPreset(presetId.toStdString());
    if (!p) return;
    document_->newProject(projectFromPreset(*p));
}

QStringList MainWindow::recentFiles() const { return QSettings().value(kRecentKey).toStringList(); }

void MainWindow::addRecentFile(const QString& path) {
    QStringList files = recentFiles();
    files.removeAll(path);
    files.prepend(path);
    while (files.size() > kMaxRecentFiles) files.removeLast();
    QSettings().setValue(kRecentKey, files);
    rebuildRecentMenu();
}

void MainWindow::rebuildRecentMenu() {
    recentMenu_->clear();
    const QStringList files = recentFiles();
    for (int i = 0; i < files.size(); ++i) {
        QAction* a = recentMenu_->addAction(QStringLiteral("&%1 %2").arg(i + 1).arg(QFileInfo(files[i]).fileName()));
        a->setToolTip(files[i]);
        const QString path = files[i];
        connect(a, &QAction::triggered, this, [this, path] {
            if (maybeSave()) openProject(path);
        });
    }
    recentMenu_->setEnabled(!files.isEmpty());
}

void MainWindow::showMessage(QMessageBox::Icon icon, const QString& title, const QString& text) {
    lastMessage_ = text;
    statusBar()->showMessage(text, 10000);
    // Non-modal: the GUI keeps running (and tests are never blocked).
    if (!messageBox_) {
        messageBox_ = new QMessageBox(this);
        messageBox_->setWindowModality(Qt::WindowModal);
    }
    messageBox_->setIcon(icon);
    messageBox_->setWindowTitle(title);
    messageBox_->setText(text);
    if (!QApplication::platformName().startsWith(QLatin1String("offscreen"))) messageBox_->open();
}

bool MainWindow::maybeSave() {
    if (!document_->isModified()) return true;
    const QMessageBox::StandardButton answer =
        askUnsaved_
            ? askUnsaved_()
            : QMessageBox::question(this, tr("Unsaved changes"),
                                    tr("%1 has unsaved changes. Save them?").arg(document_->displayName()),
                                    QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Save);
    if (answer == QMessageBox::Save) return save();
    return answer == QMessageBox::Discard;
}

void MainWindow::closeEvent(QCloseEvent* e) {
    if (!maybeSave()) {
        e->ignore();
        return;
    }
    QSettings settings;
    settings.setValue(kGeometryKey, saveGeometry());
    settings.setValue(kStateKey, saveState());
    autosave_->removeFile();  // a normal end: nothing to recover
    e->accept();
}

void MainWindow::showUserGuide(const QString& section) {
    auto* dialog = new QDialog(this);
    dialog->setAttribute(Qt::WA_DeleteOnClose);
    dialog->setWindowTitle(tr("MAV Risk Studio — user guide"));
    auto* layout = new QVBoxLayout(dialog);
    auto* browser = new QTextBrowser;
    QFile guide(QStringLiteral(":/user-guide.md"));
    if (guide.open(QIODevice::ReadOnly)) browser->setMarkdown(QString::fromUtf8(guide.readAll()));
    // Opened at the section asked for: its heading at the top.
    for (QTextBlock b = browser->document()->begin(); !section.isEmpty() && b.isValid(); b = b.next())
        if (b.blockFormat().headingLevel() > 0 && b.text() == section) {
            QTextCursor at(browser->document()->lastBlock());
            browser->setTextCursor(at);
            browser->ensureCursorVisible();  // to the end first, so the heading then comes to the top
            browser->setTextCursor(QTextCursor(b));
            browser->ensureCursorVisible();
            break;
        }
    layout->addWidget(browser);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close);
    connect(buttons, &QDialogButtonBox::rejected, dialog, &QDialog::close);
    layout->addWidget(buttons);
    dialog->resize(720, 640);
    dialog->show();
}

void MainWindow::showAbout() { QMessageBox::about(this, tr("About MAV Risk Studio"), widgets::aboutHtml()); }

void MainWindow::chooseExport(const QString& which, const QString& filter, const QString& suffix) {
    const QString base = QDir(QFileInfo(document_->filePath()).absolutePath())
                             .filePath(document_->displayName() + QLatin1Char('-') + which + QLatin1Char('.') + suffix);
    const QString path = QFileDialog::getSaveFileName(this, tr("Export"), base, filter);
    if (!path.isEmpty() && exportView(which, path)) statusBar()->showMessage(tr("Exported %1").arg(path), 5000);
}

bool MainWindow::exportView(const QString& which, const QString& path) {
    try {
        if (which == QLatin1String("csv")) {
            faultMatrix_->exportCsv(path);
            return QFileInfo::exists(path);
        }
        if (which == QLatin1String("vtp") || which == QLatin1String("obj")) {
            setView_->exportMeshes(path);
            return true;
        }
        QImage image;
        if (which == QLatin1String("layout"))
            image = rotorEditor_->grab().toImage();
        else if (which == QLatin1String("3d"))
            image = setView_->grabImage();
        else if (which == QLatin1String("hover"))
            image = hoverView_->grab().toImage();
        else if (which == QLatin1String("faults"))
            image = faultMatrix_->grab().toImage();
        else if (which == QLatin1String("mission"))
            image = missionEditor_->grab().toImage();
        else if (which == QLatin1String("planner"))
            image = plannerPanel_->grab().toImage();
        else if (which == QLatin1String("readiness"))
            image = readinessMap_->grab().toImage();
        else if (which == QLatin1String("contingency"))
            image = contingencyMap_->grab().toImage();
        else if (which == QLatin1String("simulation"))
            image = simulationPanel_->grab().toImage();
        else if (which == QLatin1String("campaign"))
            image = campaignPanel_->grab().toImage();
        else if (which == QLatin1String("path"))
            image = pathView_->grabImage();
        else
            image = grab().toImage();
        if (image.isNull() || !image.save(path)) throw FileError(path.toStdString() + ": cannot write image");
        return true;
    } catch (const Error& e) {
        showMessage(QMessageBox::Critical, tr("Export failed"), QString::fromStdString(e.what()));
        return false;
    }
}

bool MainWindow::exportReport(const QString& path) {
    if (const QString error = report::checkReportPath(path); !error.isEmpty()) {
        showMessage(QMessageBox::Critical, tr("Report failed"), error);
        return false;
    }
    // On the GUI thread only what needs it: the 3D path picture (VTK, GL) and the simulation plots
    // (Qt Charts), a fraction of a second. The analyses, the painted figures and the PDF or HTML are
    // built in the background; the window keeps working and Cancel stops it.
    report::ReportOptions options;
    options.tablesDirectory = report::studioTablesDirectory(path);
    const Project project = document_->project();
    const std::shared_ptr<const studio::SimulationRun> simulation = document_->simulation();
    report::renderReportPictures(project, simulation.get(), options);
    reportProgress_->setValue(0);
    statusBar()->showMessage(tr("Writing the report %1…").arg(path));
    reportJob_->submit(
        [project, simulation, path, options](ProgressSink& progress) mutable {
            options.progress = &progress;
            const QString error = report::writeProjectReport(project, simulation.get(), path, options);
            if (!error.isEmpty()) throw Error(error.toStdString());
            return path;
        },
        true);
    return true;
}

bool MainWindow::isExportingReport() const { return reportJob_->isBusy(); }

void MainWindow::cancelReport() {
    if (!reportJob_->isBusy()) return;
    reportJob_->cancel();
    const QString message = tr("Report cancelled: nothing was written.");
    lastMessage_ = message;
    statusBar()->showMessage(message, 10000);
    emit reportFinished(false, message);
}

QStringList MainWindow::saveScreenshots(const QString& directory, const QString& prefix) {
    QDir().mkpath(directory);
    QStringList written;
    const std::pair<const char*, const char*> views[] = {{"window", "main-window.png"},
                                                         {"layout", "rotor-editor.png"},
                                                         {"faults", "fault-matrix.png"},
                                                         {"3d", "admissible-set-3d.png"},
                                                         {"hover", "hover-section.png"}};
    for (const auto& [which, file] : views) {
        const QString path = QDir(directory).filePath(prefix + QString::fromLatin1(file));
        if (exportView(QString::fromLatin1(which), path)) written << path;
    }
    return written;
}

}  // namespace mavrisk::app
