// mavrisk-studio-test: the studio with the drivers that tests and the documentation's screenshots
// need, built with the tests and never installed (the shipped mavrisk-studio has none of them).
#include <QApplication>
#include <QComboBox>
#include <QDir>
#include <QDockWidget>
#include <QFileInfo>
#include <QListWidget>
#include <QMessageBox>
#include <QSpinBox>
#include <QTimer>
#include <cstdio>
#include <filesystem>
#include <iterator>
#include <string>
#include <string_view>

#include "app/main_window.h"
#include "app/studio.h"
#include "core/analysis/faults.h"
#include "core/base/errors.h"
#include "core/planning/design_store.h"
#include "studio/autosave.h"
#include "studio/document.h"
#include "widgets/mission/campaign_panel.h"
#include "widgets/mission/planner_panel.h"
#include "widgets/mission/simulation_panel.h"

namespace mavrisk {

namespace {

// Screenshot mode, used to make the documentation's screenshots with the studio itself under Xvfb:
//   MAVRISK_SCREENSHOT_DIR=dir          where the PNGs go (turns the mode on)
//   MAVRISK_SCREENSHOT_FAULT=1,2        fault selected for the design views
//   MAVRISK_SCREENSHOT_PREFIX=name-     file name prefix
//   MAVRISK_SCREENSHOT_PLAN=1           run the planner comparison over all single faults first
//                                       (when the project holds no current one)
//   MAVRISK_SCREENSHOT_BOTH_MODELS=1    that run on both wrench models (always run then), and the
//                                       planner picture shows the side-by-side table
//   MAVRISK_SCREENSHOT_SIMULATE=RIP     fly that plan with its worst single fault at its worst moment
//   MAVRISK_SCREENSHOT_CAMPAIGN=RIP,RSP  fly a campaign of those plans (all single faults) first
//   MAVRISK_SCREENSHOT_CAMPAIGN_TIMES=K  its fault times per mode (default 10)
// Once everything is computed, each view is brought to the front, drawn and written; then it quits.
class ScreenshotSequence : public QObject {
public:
    ScreenshotSequence(app::MainWindow& window, QString directory, QString faultSpec, QString prefix, bool plan,
                       QString simulate)
        : QObject(&window),
          window_(window),
          doc_(window.document()),
          directory_(std::move(directory)),
          faultSpec_(std::move(faultSpec)),
          prefix_(std::move(prefix)),
          plan_(plan),
          simulate_(std::move(simulate)) {
        connect(doc_, &studio::Document::sectionsUpdated, this, &ScreenshotSequence::advance);
        connect(doc_, &studio::Document::faultTableUpdated, this, &ScreenshotSequence::advance);
        connect(window.plannerPanel(), &widgets::PlannerPanel::runFinished, this, &ScreenshotSequence::advance);
        connect(window.simulationPanel(), &widgets::SimulationPanel::runFinished, this, &ScreenshotSequence::advance);
        connect(window.campaignPanel(), &widgets::CampaignPanel::runFinished, this, &ScreenshotSequence::advance);
        connect(window.campaignPanel(), &widgets::CampaignPanel::mapUpdated, this, &ScreenshotSequence::advance);
    }

private:
    enum class Stage { Analysis, Planning, Simulating, Campaign, Fault, Shooting };

    void advance() {
        if (stage_ == Stage::Shooting || !doc_->analysisIsCurrent()) return;
        if (window_.plannerPanel()->isRunning() || window_.simulationPanel()->isRunning() ||
            window_.campaignPanel()->isRunning())
            return;
        if (stage_ == Stage::Analysis) {
            stage_ = Stage::Planning;
            if (plan_ && (!doc_->designIsCurrent() || bothModels_)) {
                window_.plannerPanel()->settings()->setModeChoice(widgets::PlannerSettingsForm::AllSingle);
                window_.plannerPanel()->settings()->setBothModels(bothModels_);
                if (window_.plannerPanel()->run()) return;  // runFinished comes back here
                fail(window_.plannerPanel()->message());
            }
        }
        if (stage_ == Stage::Planning) {
            stage_ = Stage::Simulating;
            if (!simulate_.isEmpty() && startWorstFlight()) return;
        }
        if (stage_ == Stage::Simulating) {
            stage_ = Stage::Campaign;
            if (!campaign_.isEmpty() && startCampaign()) return;
        }
        if (stage_ == Stage::Campaign) {
            // The figure's margins are computed in the background after the result is stored.
            const auto& data = window_.campaignPanel()->mapData();
            if (!campaign_.isEmpty() && doc_->project().campaign &&
                (!data || data->campaign != doc_->project().campaign))
                return;  // mapUpdated comes back here
            stage_ = Stage::Fault;
            if (!faultSpec_.isEmpty()) {
                try {
                    doc_->setCurrentFault(parseFaultSpec(faultSpec_.toStdString(), doc_->airframe().rotorCount()));
                    return;  // wait for the fault's sections
                } catch (const Error& e) {
                    fail(QString::fromStdString(e.what()));
                }
            }
        }
        stage_ = Stage::Shooting;
        QTimer::singleShot(500, this, [this] { shoot(0); });
    }

    // A grid campaign of the named plans over every single fault.
    bool startCampaign() {
        widgets::CampaignPanel* panel = window_.campaignPanel();
        const QStringList names = campaign_.split(QLatin1Char(','), Qt::SkipEmptyParts);
        for (int i = 0; i < panel->planList()->count(); ++i) {
            QListWidgetItem* item = panel->planList()->item(i);
            item->setCheckState(names.contains(item->text()) ? Qt::Checked : Qt::Unchecked);
        }
        panel->modeCombo()->setCurrentIndex(widgets::CampaignPanel::AllSingle);
        panel->samplingCombo()->setCurrentIndex(0);
        const int times = qEnvironmentVariableIntValue("MAVRISK_SCREENSHOT_CAMPAIGN_TIMES");
        panel->timesSpin()->setValue(times > 0 ? times : 10);
        if (!panel->run()) {
            fail(panel->message());
            return false;
        }
        return true;
    }

    // The plan's worst single fault at its worst moment: its most negative readiness margin.
    bool startWorstFlight() {
        const Project& p = doc_->project();
        const planning::PlannerRun* run =
            p.design ? planning::findComparisonRun(p.design->result, simulate_.toStdString()) : nullptr;
        const std::optional<planning::WorstMoment> worst = run ? planning::worstMoment(*p.design, *run) : std::nullopt;
        if (!worst) {
            fail(QStringLiteral("no planner run '%1' with readiness margins in the project's comparison")
                     .arg(simulate_));
            return false;
        }
        doc_->setSelectedPlanner(simulate_);
        doc_->setCurrentFault(p.design->modes.at(worst->mode));
        doc_->setCurrentTime(worst->time_s);
        widgets::SimulationPanel* panel = window_.simulationPanel();
        if (!panel->useReadinessSelection() || !panel->run()) {
            fail(panel->message());
            return false;
        }
        return true;
    }

    void shoot(std::size_t index) {
        struct Shot {
            const char* dock;  // brought to the front first (nullptr: none)
            const char* which;
            const char* file;
        };
        static const Shot shots[] = {
            {"faultMatrixDock", "layout", "rotor-editor.png"},
            {"faultMatrixDock", "faults", "fault-matrix.png"},
            {"admissibleSetDock", "3d", "admissible-set-3d.png"},
            {"hoverSectionDock", "hover", "hover-section.png"},
            {"faultMatrixDock", "window", "main-window.png"},
            {"missionDock", "mission", "mission-editor.png"},
            {"plannerDock", "planner", "planner-comparison.png"},
            {"readinessDock", "readiness", "fault-readiness.png"},
            {"simulationDock", "simulation", "simulation.png"},
            {"campaignDock", "campaign", "campaign.png"},
            {"pathDock", "path", "path-3d.png"},
            {"readinessDock", "window", "mission-window.png"},
        };
        if (index >= std::size(shots)) {
            QApplication::exit(failed_ ? 1 : 0);
            return;
        }
        const Shot& shot = shots[index];
        const bool missionShot = index >= 5;
        if (missionShot && !doc_->project().design) {  // nothing planned: only the design views
            shoot(std::size(shots));
            return;
        }
        if (index == 5) window_.showMissionLayout();  // the mission views with room for their tables
        if (QDockWidget* d = window_.dock(QString::fromLatin1(shot.dock))) d->raise();
        if (bothModels_ && std::string_view(shot.which) == "planner")
            window_.plannerPanel()->showTable(widgets::PlannerPanel::WrenchModels);
        if (std::string_view(shot.file) == "mission-window.png")
            if (QDockWidget* d = window_.dock(QStringLiteral("pathDock"))) d->raise();
        // Let the raised dock lay out and draw before grabbing it.
        QTimer::singleShot(400, this, [this, index, shot] {
            const QString path = QDir(directory_).filePath(prefix_ + QString::fromLatin1(shot.file));
            if (window_.exportView(QString::fromLatin1(shot.which), path))
                std::printf("wrote %s\n", qPrintable(path));
            else
                failed_ = true;
            shoot(index + 1);
        });
    }

    void fail(const QString& message) {
        failed_ = true;
        std::fprintf(stderr, "mavrisk: %s\n", qPrintable(message));
    }

    app::MainWindow& window_;
    studio::Document* doc_;
    QString directory_, faultSpec_, prefix_;
    bool plan_;
    QString simulate_;
    QString campaign_ = qEnvironmentVariable("MAVRISK_SCREENSHOT_CAMPAIGN");
    bool bothModels_ = qEnvironmentVariableIntValue("MAVRISK_SCREENSHOT_BOTH_MODELS") == 1;
    Stage stage_ = Stage::Analysis;
    bool failed_ = false;
};

// The studio driven by the test of a killed session (tests/app/test_recovery.cpp):
//   MAVRISK_TEST_RECOVERY_ANSWER=recover|discard|later  answers the recovery question
//   MAVRISK_TEST_EDIT_MASS=KG       an undoable edit of the airframe mass once started
//   MAVRISK_TEST_REPORT_AND_QUIT=1  prints the open project's state and quits
StudioHooks recoveryTestHooks() {
    StudioHooks hooks;
    const QString answer = qEnvironmentVariable("MAVRISK_TEST_RECOVERY_ANSWER");
    if (!answer.isEmpty())
        hooks.beforeRecovery = [answer](app::MainWindow& window) {
            window.setRecoveryQuestion([answer](const QString&) {
                return answer == QLatin1String("recover")   ? QMessageBox::Yes
                       : answer == QLatin1String("discard") ? QMessageBox::No
                                                            : QMessageBox::Cancel;
            });
        };
    hooks.beforeShow = [](app::MainWindow& window) -> std::optional<int> {
        bool ok = false;
        const double mass = qEnvironmentVariable("MAVRISK_TEST_EDIT_MASS").toDouble(&ok);
        if (ok) {
            Airframe a = window.document()->airframe();
            a.mass_kg = mass;
            const QString refused = window.document()->editAirframe(a, QStringLiteral("Mass (test hook)")).message();
            std::printf("edited: %s\n", refused.isEmpty() ? "mass" : qPrintable(refused));
            std::fflush(stdout);
        }
        if (qEnvironmentVariable("MAVRISK_TEST_REPORT_AND_QUIT") == QLatin1String("1")) {
            const studio::Document* d = window.document();
            std::printf("project: name=%s mass=%.17g modified=%d autosaved=%d file=%s\n", d->project().name.c_str(),
                        d->airframe().mass_kg, d->isModified() ? 1 : 0,
                        QFileInfo::exists(window.autosave()->filePath()) ? 1 : 0, qPrintable(d->filePath()));
            std::fflush(stdout);
            return 0;
        }
        return std::nullopt;
    };
    return hooks;
}

StudioHooks screenshotHooks(const QString& directory) {
    StudioHooks hooks;
    hooks.offerRecovery = false;
    hooks.beforeShow = [directory](app::MainWindow& window) -> std::optional<int> {
        QDir().mkpath(directory);
        new ScreenshotSequence(window, QDir(directory).absolutePath(), qEnvironmentVariable("MAVRISK_SCREENSHOT_FAULT"),
                               qEnvironmentVariable("MAVRISK_SCREENSHOT_PREFIX"),
                               qEnvironmentVariable("MAVRISK_SCREENSHOT_PLAN") == QLatin1String("1"),
                               qEnvironmentVariable("MAVRISK_SCREENSHOT_SIMULATE"));
        return std::nullopt;
    };
    hooks.afterShow = [](app::MainWindow& window) {
        window.resize(1600, 1000);  // same framing on every machine, whatever the saved layout
        QTimer::singleShot(0, &window, &app::MainWindow::resetLayout);
    };
    return hooks;
}

// The sample projects of the build tree: <build>/share/mavrisk/projects, this executable being
// <build>/tests/app/mavrisk-studio-test.
std::string sampleProjectsDir(const char* argv0) {
    std::error_code ec;
    std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (ec) exe = std::filesystem::absolute(argv0, ec);
    return (exe.parent_path().parent_path().parent_path() / "share" / "mavrisk" / "projects")
        .lexically_normal()
        .string();
}

}  // namespace

}  // namespace mavrisk

int main(int argc, char** argv) {
    const std::string projects = mavrisk::sampleProjectsDir(argv[0]);
    const QString shots = qEnvironmentVariable("MAVRISK_SCREENSHOT_DIR");
    return mavrisk::runStudio(argc, argv, projects.c_str(),
                              shots.isEmpty() ? mavrisk::recoveryTestHooks() : mavrisk::screenshotHooks(shots));
}
