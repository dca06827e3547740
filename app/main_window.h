#pragma once
// The studio's main window: menus, toolbar, docks (fault matrix, 3D admissible set, hover section,
// undo history) around the rotor editor, recent files and window state in QSettings, status bar
// with the airframe summary. It owns the Document; each view is its own class.
#include <QMainWindow>
#include <QMessageBox>
#include <functional>

#include "core/analysis/wrench6d.h"

class QLabel;
class QMenu;
class QUndoView;
class QDockWidget;
class QProgressBar;
class QToolButton;

namespace mavrisk::studio {
class Document;
class Autosave;
template <class T>
class BackgroundJob;
}  // namespace mavrisk::studio

namespace mavrisk::widgets {
class RotorEditor;
class FaultMatrixView;
class AdmissibleSetView;
class HoverSectionView;
class MissionEditor;
class PlannerPanel;
class LayoutSearchPanel;
class FaultAuditPanel;
class GeometryOptimiserPanel;
class PathView;
class ReadinessMapView;
class SimulationPanel;
class CampaignPanel;
class ContingencyMapView;
class WelcomePanel;
}  // namespace mavrisk::widgets

namespace mavrisk::app {

class MainWindow : public QMainWindow {
    Q_OBJECT
public:
    // `projectsDir` holds the bundled sample projects (default: octo-ppnnppnn.json).
    explicit MainWindow(const QString& projectsDir, QWidget* parent = nullptr);
    ~MainWindow() override;

    studio::Document* document() const { return document_; }
    widgets::RotorEditor* rotorEditor() const { return rotorEditor_; }
    widgets::FaultMatrixView* faultMatrix() const { return faultMatrix_; }
    widgets::AdmissibleSetView* admissibleSetView() const { return setView_; }
    widgets::HoverSectionView* hoverSectionView() const { return hoverView_; }
    widgets::MissionEditor* missionEditor() const { return missionEditor_; }
    widgets::PlannerPanel* plannerPanel() const { return plannerPanel_; }
    widgets::LayoutSearchPanel* layoutSearchPanel() const { return layoutSearchPanel_; }
    widgets::FaultAuditPanel* faultAuditPanel() const { return faultAuditPanel_; }
    widgets::GeometryOptimiserPanel* geometryOptimiserPanel() const { return geometryOptimiserPanel_; }
    widgets::PathView* pathView() const { return pathView_; }
    widgets::ReadinessMapView* readinessMap() const { return readinessMap_; }
    widgets::SimulationPanel* simulationPanel() const { return simulationPanel_; }
    widgets::CampaignPanel* campaignPanel() const { return campaignPanel_; }
    widgets::ContingencyMapView* contingencyMap() const { return contingencyMap_; }
    widgets::WelcomePanel* welcomePanel() const { return welcome_; }
    QDockWidget* dock(const QString& objectName) const;

    QString defaultProjectPath() const;
    // A new untitled project from the bundled template (the sample octocopter): the sample file is
    // read, never the save target; Save asks where to write. Falls back to the built-in preset.
    void newFromTemplate();
    // Where Save / Save As start when the project has no file (never the bundled samples' folder).
    QString defaultSaveDirectory() const;
    // Opens a project; on error shows the loader's message, keeps the current project and
    // returns false.
    bool openProject(const QString& path);
    bool save();
    bool saveAs(const QString& path);
    void newFromPreset(const QString& presetId);
    QStringList recentFiles() const;

    // Writes <prefix>main-window.png plus one PNG per view into `directory`.
    QStringList saveScreenshots(const QString& directory, const QString& prefix = {});
    // "layout", "3d", "hover", "faults", "mission", "planner", "readiness", "simulation", "path", "window"
    bool exportView(const QString& which, const QString& path);
    // HTML or PDF by the suffix, written in a background job (progress and Cancel in the status
    // bar): false, with the message shown, when the path is refused at once; else reportFinished
    // follows (written, or the message of the failure or cancel).
    bool exportReport(const QString& path);
    bool isExportingReport() const;
    void cancelReport();

    // Docks back in place, sized for the current window size (the design layout: airframe, fault
    // matrix and sets in front).
    void resetLayout();
    // The same docks with the mission views in front and the bottom docks given most of the height.
    void showMissionLayout();
    // The size of a first window (no saved geometry): fits the screen's free area with its frame.
    QSize initialWindowSize() const;

    // Analysis > Wrench model: the 4-D (paper's) and 6-D actions (tests trigger them).
    QAction* wrenchModelAction(WrenchModel model) const { return model == WrenchModel::Full6D ? wrench6d_ : wrench4d_; }

    // The last error or warning shown to the user (tests read it; boxes are non-modal).
    QString lastMessage() const { return lastMessage_; }
    // Replaces the "save changes?" question (tests); returns Save, Discard or Cancel.
    void setUnsavedChangesQuestion(std::function<QMessageBox::StandardButton()> ask) { askUnsaved_ = std::move(ask); }
    // True when it is fine to drop the current project (saved, discarded, or nothing to save).
    bool maybeSave();

    // Autosave of unsaved changes to a recovery file (widgets/autosave.h).
    studio::Autosave* autosave() const { return autosave_; }
    // Offers back the work of a studio that crashed (its recovery file): Yes recovers it as the
    // open project (modified, same file), No discards the file, Cancel keeps it for the next start.
    // Returns true when a project was recovered.
    bool offerRecovery();
    // Replaces the recovery question (tests); gets the description, returns Yes, No or Cancel.
    void setRecoveryQuestion(std::function<QMessageBox::StandardButton(const QString&)> ask) {
        askRecovery_ = std::move(ask);
    }

signals:
    void reportFinished(bool written, const QString& pathOrMessage);

protected:
    void closeEvent(QCloseEvent* e) override;
    void showEvent(QShowEvent* e) override;

private:
    void createActions();
    void createDocks();
    void arrangeMissionDocks();
    void showWholeTabTexts();
    void arrangeDocks();  // the design layout's docks, sized for the window
    void updateTitle();
    void updateStatus();
    void addRecentFile(const QString& path);
    void rebuildRecentMenu();
    void showMessage(QMessageBox::Icon icon, const QString& title, const QString& text);
    void showUserGuide(const QString& section = {});  // at the heading `section` when given
    void showAbout();
    void chooseExport(const QString& which, const QString& filter, const QString& suffix);

    QString projectsDir_;
    studio::Document* document_;
    widgets::RotorEditor* rotorEditor_;
    widgets::FaultMatrixView* faultMatrix_;
    widgets::AdmissibleSetView* setView_;
    widgets::HoverSectionView* hoverView_;
    widgets::MissionEditor* missionEditor_;
    widgets::PlannerPanel* plannerPanel_;
    widgets::LayoutSearchPanel* layoutSearchPanel_;
    widgets::FaultAuditPanel* faultAuditPanel_;
    widgets::GeometryOptimiserPanel* geometryOptimiserPanel_;
    widgets::PathView* pathView_;
    widgets::ReadinessMapView* readinessMap_;
    widgets::SimulationPanel* simulationPanel_;
    widgets::CampaignPanel* campaignPanel_;
    widgets::ContingencyMapView* contingencyMap_;
    widgets::WelcomePanel* welcome_;
    QUndoView* undoView_;
    QAction* wrench4d_ = nullptr;  // Analysis > Wrench model (exclusive, mirrors the project's block)
    QAction* wrench6d_ = nullptr;
    QMenu* recentMenu_ = nullptr;
    QMenu* viewMenu_ = nullptr;
    QLabel* statusSummary_;
    QLabel* statusAnalysis_;
    QMessageBox* messageBox_ = nullptr;
    QString lastMessage_;
    bool layoutApplied_ = false;
    std::function<QMessageBox::StandardButton()> askUnsaved_;
    std::function<QMessageBox::StandardButton(const QString&)> askRecovery_;
    studio::Autosave* autosave_;
    QProgressBar* reportProgress_;
    QToolButton* cancelReport_;
    studio::BackgroundJob<QString>* reportJob_;
};

}  // namespace mavrisk::app
