#include "widgets/mission/planner_settings_form.h"

#include <QButtonGroup>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QLocale>
#include <QRadioButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "core/base/errors.h"
#include "core/project/design_requests.h"
#include "core/project/flight.h"
#include "core/project/project.h"
#include "studio/document.h"
#include "widgets/mission/detection_choice.h"

namespace mavrisk::widgets {

namespace {

std::vector<std::string> specsOf(const std::vector<FaultCase>& modes) {
    std::vector<std::string> out;
    for (const FaultCase& f : modes) out.push_back(f.spec());
    return out;
}

}  // namespace

PlannerSettingsForm::PlannerSettingsForm(studio::Document* document, QWidget* parent)
    : QWidget(parent), document_(document) {
    auto* sv = new QVBoxLayout(this);
    sv->setContentsMargins(0, 0, 0, 0);
    auto* modesBox = new QGroupBox(tr("(a) Fault modes of interest"));
    auto* mv = new QVBoxLayout(modesBox);
    auto* choiceRow = new QHBoxLayout;
    allSingle_ = new QRadioButton(tr("all single faults"));
    allDouble_ = new QRadioButton(tr("all double faults"));
    list_ = new QRadioButton(tr("list:"));
    allSingle_->setObjectName("modesAllSingle");
    allDouble_->setObjectName("modesAllDouble");
    list_->setObjectName("modesList");
    auto* group = new QButtonGroup(this);
    group->addButton(allSingle_, AllSingle);
    group->addButton(allDouble_, AllDouble);
    group->addButton(list_, List);
    choiceRow->addWidget(allSingle_);
    choiceRow->addWidget(allDouble_);
    choiceRow->addWidget(list_);
    listText_ = new QLineEdit;
    listText_->setObjectName("modesListText");
    listText_->setPlaceholderText("M1, M3, 2+5, M4:40%");
    listText_->setToolTip(
        tr("Comma-separated modes: M1 (rotor 1 failed), M16 or 1+6 (rotors 1 and 6), M4:40% "
           "(rotor 4 at 40 % capacity)"));
    choiceRow->addWidget(listText_, 1);
    mv->addLayout(choiceRow);
    rotorBoxHolder_ = new QWidget;
    rotorBoxLayout_ = new QGridLayout(rotorBoxHolder_);
    rotorBoxLayout_->setContentsMargins(0, 0, 0, 0);
    mv->addWidget(rotorBoxHolder_);
    connect(group, &QButtonGroup::idClicked, this, [this](int id) {
        if (!refreshing_) setModeChoice(static_cast<ModeChoice>(id), listText_->text());
    });
    connect(listText_, &QLineEdit::editingFinished, this, &PlannerSettingsForm::applyListText);

    fmea_ = new QGroupBox(tr("Failure probabilities (FMEA): drop improbable modes"));
    fmea_->setObjectName("fmeaBox");
    fmea_->setCheckable(true);
    auto* fmeaOuter = new QVBoxLayout(fmea_);
    auto* fmeaBody = new QWidget;  // hidden while the box is unchecked: the dock stays compact
    fmeaOuter->addWidget(fmeaBody);
    auto* fv = new QVBoxLayout(fmeaBody);
    fv->setContentsMargins(0, 0, 0, 0);
    connect(fmea_, &QGroupBox::toggled, fmeaBody, &QWidget::setVisible);
    probabilities_ = new QTableWidget(0, 1);
    probabilities_->setObjectName("rotorFailureProbability");
    probabilities_->setHorizontalHeaderLabels({tr("p_i (failure probability per rotor)")});
    probabilities_->horizontalHeader()->setStretchLastSection(true);
    probabilities_->setMaximumHeight(140);
    fv->addWidget(probabilities_);
    auto* minRow = new QFormLayout;
    minimumProbability_ = new QLineEdit;
    minimumProbability_->setObjectName("minimumModeProbability");
    minimumProbability_->setToolTip(
        tr("Modes with P(F) = prod_{i in F} p_i prod_{j not in F} (1 - p_j) below this are "
           "dropped at step (a)"));
    minRow->addRow(tr("Minimum mode probability"), minimumProbability_);
    fv->addLayout(minRow);
    connect(fmea_, &QGroupBox::toggled, this, [this] {
        if (!refreshing_) applyProbabilityFields();
    });
    connect(probabilities_, &QTableWidget::cellChanged, this, [this] {
        if (!refreshing_) applyProbabilityFields();
    });
    connect(minimumProbability_, &QLineEdit::editingFinished, this, &PlannerSettingsForm::applyProbabilityFields);

    auto* timeBox = new QGroupBox(tr("Mission time and RSP*"));
    auto* tg = new QGridLayout(timeBox);
    minimumTime_ = new QRadioButton(tr("minimum-time search (steps b-f)"));
    minimumTime_->setObjectName("minimumTimeSearch");
    fixedTimeButton_ = new QRadioButton(tr("fixed time T [s]:"));
    fixedTimeButton_->setObjectName("fixedTimeChoice");
    minimumTime_->setChecked(true);
    fixedTime_ = new QLineEdit("20");
    fixedTime_->setObjectName("fixedTime");
    fixedTime_->setEnabled(false);
    connect(fixedTimeButton_, &QRadioButton::toggled, fixedTime_, &QWidget::setEnabled);
    rspRounds_ = new QSpinBox;
    rspRounds_->setObjectName("rspStarMaxRounds");
    rspRounds_->setRange(0, 1000);
    rspRounds_->setToolTip(tr("RSP*: re-select the still violated inequalities at most this many times"));
    tg->addWidget(minimumTime_, 0, 0, 1, 2);
    tg->addWidget(fixedTimeButton_, 1, 0);
    tg->addWidget(fixedTime_, 1, 1);
    tg->addWidget(new QLabel(tr("RSP* max rounds")), 2, 0);
    tg->addWidget(rspRounds_, 2, 1);
    wrenchModel_ = new QComboBox;
    wrenchModel_->setObjectName("wrenchModel");
    wrenchModel_->addItem(tr("linearised (paper)"), static_cast<int>(planning::WrenchModel::Linearised));
    wrenchModel_->addItem(tr("exact (flight-ready)"), static_cast<int>(planning::WrenchModel::Exact));
    wrenchModel_->setToolTip(
        tr("The wrench the admissible-set inequalities are imposed on and readiness is measured with: the "
           "paper's linearised flat map T = m (g + z''), tau = J [phi'', theta'', psi''] (Cases 1-3), or the "
           "exact rigid-body flat wrench T = m |a + g e_z|, tau = J omega' + omega x J omega, planned by "
           "sequential convex programming"));
    tg->addWidget(new QLabel(tr("Wrench model")), 3, 0);
    tg->addWidget(wrenchModel_, 3, 1);
    bothModels_ = new QCheckBox(tr("both wrench models side by side"));
    bothModels_->setObjectName("bothWrenchModels");
    bothModels_->setToolTip(
        tr("Also run the design procedure on the other wrench model, in the same background job, and show every "
           "planner on both in the tab 'Both wrench models': the time cost of flight-readiness. The exact model's "
           "design solves a sequence of QPs per plan and takes minutes on the default project."));
    tg->addWidget(bothModels_, 4, 0, 1, 2);
    planInAir_ = new QCheckBox(tr("drag in the exact wrench"));
    planInAir_->setObjectName("plannerAerodynamics");
    planInAir_->setToolTip(
        tr("Body drag, rotor drag and rolling moment (the airframe's aerodynamic coefficients, the simulation's "
           "laws) in the exact flat wrench at the planned velocity, through each design wind. The linearised "
           "model does not see the air."));
    designWinds_ = new QLineEdit;
    designWinds_->setObjectName("designWinds");
    designWinds_->setPlaceholderText(tr("calm; e.g. 5,0,0; -5,0,0"));
    designWinds_->setToolTip(
        tr("Design winds in the world frame (ENU) [m/s], 'vx,vy,vz' separated by ';', each "
           "at most 50 m/s: every inequality holds at each of them. Empty: calm air."));
    tg->addWidget(planInAir_, 5, 0, 1, 2);
    tg->addWidget(new QLabel(tr("Design winds [m/s]")), 6, 0);
    tg->addWidget(designWinds_, 6, 1);
    auto applyAir = [this] {
        if (refreshing_) return;
        std::vector<Eigen::Vector3d> winds;
        const QStringList parts = designWinds_->text().split(';', Qt::SkipEmptyParts);
        for (int i = 0; i < parts.size(); ++i) {
            const QStringList xyz = parts[i].split(',');
            Eigen::Vector3d w;
            bool ok = xyz.size() == 3;
            for (int k = 0; ok && k < 3; ++k) w[k] = QLocale::c().toDouble(xyz[k].trimmed(), &ok);
            if (!ok) {
                report(
                    tr("planner.design_winds[%1]: '%2' is not three numbers vx,vy,vz").arg(i).arg(parts[i].trimmed()));
                return;
            }
            winds.push_back(w);
        }
        setPlannerAir(planInAir_->isChecked(), winds);
    };
    requireContingency_ = new QCheckBox(tr("contingency-ready plans"));
    requireContingency_->setObjectName("requireContingency");
    requireContingency_->setToolTip(
        tr("The RIP and RSP minimum-time searches accept a time only when the plan's contingency tree (every mode "
           "of interest at fault times on the grid, a recovery branch planned after the detector's expected "
           "delay) has a branch in every cell: the fastest plans with a way out everywhere. The results show what "
           "that costs. Each tree plans a branch per cell: a coarse grid keeps it short."));
    contingencyStep_ = new QLineEdit("0.25");
    contingencyStep_->setObjectName("contingencyStep");
    contingencyStep_->setToolTip(tr("Fault times 0, step, 2 step, ... of the contingency tree [s]"));
    contingencyDetection_ = new DetectionChoice(true);
    contingencyDetection_->setObjectName("contingencyDetection");
    contingencyDetection_->setToolTip(
        tr("The detector whose expected delay the branches start after (plan default: the plan flights' "
           "detector, rls unless the simulation block says otherwise)"));
    tg->addWidget(requireContingency_, 7, 0, 1, 2);
    tg->addWidget(new QLabel(tr("Contingency grid step [s]")), 8, 0);
    tg->addWidget(contingencyStep_, 8, 1);
    tg->addWidget(new QLabel(tr("Contingency detection")), 9, 0);
    tg->addWidget(contingencyDetection_, 9, 1);
    auto applyContingency = [this] {
        if (refreshing_) return;
        bool ok = false;
        const double step = QLocale::c().toDouble(contingencyStep_->text().trimmed(), &ok);
        if (!ok) {
            report(tr("planner.require_contingency.step: '%1' is not a number of seconds")
                       .arg(contingencyStep_->text().trimmed()));
            refresh();
            return;
        }
        std::string detection;
        if (contingencyDetection_->mode())
            detection =
                sim::detectionSpec(contingencyDetection_->settings(planFlightSettings(document_->project()).detection));
        setRequireContingency(requireContingency_->isChecked(), step, detection);
    };
    connect(requireContingency_, &QCheckBox::toggled, this, applyContingency);
    connect(contingencyStep_, &QLineEdit::editingFinished, this, applyContingency);
    connect(contingencyDetection_->combo(), &QComboBox::activated, this, applyContingency);
    connect(contingencyDetection_->delaySpin(), &QDoubleSpinBox::editingFinished, this, applyContingency);
    connect(planInAir_, &QCheckBox::toggled, this, applyAir);
    connect(designWinds_, &QLineEdit::editingFinished, this, applyAir);
    connect(wrenchModel_, &QComboBox::currentIndexChanged, this, [this] {
        if (!refreshing_) setWrenchModel(static_cast<planning::WrenchModel>(wrenchModel_->currentData().toInt()));
    });
    connect(rspRounds_, &QSpinBox::editingFinished, this, [this] {
        if (!refreshing_) setRspStarMaxRounds(rspRounds_->value());
    });

    auto* top = new QHBoxLayout;
    top->addWidget(modesBox, 3);
    auto* right = new QVBoxLayout;
    right->addWidget(timeBox);
    right->addStretch(1);
    top->addLayout(right, 1);
    sv->addLayout(top);
    sv->addWidget(fmea_);
    sv->addStretch(1);  // spare height goes below the settings, not into the group boxes

    connect(document_, &studio::Document::plannerSettingsChanged, this, &PlannerSettingsForm::refresh);
    connect(document_, &studio::Document::projectChanged, this, [this] {
        if (static_cast<int>(rotorBoxes_.size()) != document_->airframe().rotorCount()) refresh();
    });
    connect(document_, &studio::Document::projectReplaced, this, &PlannerSettingsForm::refresh);
    refresh();
}

QString PlannerSettingsForm::report(const QString& message) {
    emit messageChanged(message);
    return message;
}

void PlannerSettingsForm::rebuildRotorBoxes(int rotorCount) {
    for (QCheckBox* b : rotorBoxes_) delete b;
    rotorBoxes_.clear();
    for (int r = 0; r < rotorCount; ++r) {
        auto* box = new QCheckBox(QStringLiteral("M%1").arg(r + 1));
        box->setObjectName(QStringLiteral("rotorMode%1").arg(r + 1));
        box->setToolTip(tr("Single failure of rotor %1 as a mode of interest").arg(r + 1));
        rotorBoxLayout_->addWidget(box, r / 8, r % 8);
        connect(box, &QCheckBox::toggled, this, [this, r](bool on) {
            if (refreshing_) return;
            // Add or remove the single fault "M<r>" in the list.
            std::vector<FaultCase> modes;
            try {
                modes = parseFaultList(listText_->text().toStdString(), document_->airframe().rotorCount());
            } catch (const Error&) {
            }
            const FaultCase single{{RotorFault{r, 0.0}}};
            modes.erase(std::remove(modes.begin(), modes.end(), single), modes.end());
            if (on) modes.push_back(single);
            setModeChoice(List, QString::fromStdString(faultListText(modes)));
        });
        rotorBoxes_.push_back(box);
    }
}

void PlannerSettingsForm::refresh() {
    refreshing_ = true;
    const planning::PlannerBlock block = document_->plannerOrDefault();
    const int rotors = document_->airframe().rotorCount();
    if (static_cast<int>(rotorBoxes_.size()) != rotors) rebuildRotorBoxes(rotors);
    std::vector<FaultCase> modes;
    // An airframe without rotors (the empty document before a project is open) has no modes: that
    // is not an error of the user's settings.
    if (rotors > 0) {
        try {
            modes = block.modes.empty() ? faultCasesOfOrder(rotors, 1) : planning::plannerModes(block, rotors);
        } catch (const Error& e) {
            report(QString::fromStdString(e.what()));
        }
    }
    const auto names = [](const std::vector<FaultCase>& v) {
        std::vector<std::string> out;
        for (const FaultCase& f : v) out.push_back(f.name());
        return out;
    };
    const bool single = block.modes.empty() || names(modes) == names(faultCasesOfOrder(rotors, 1));
    const bool dbl = rotors >= 2 && names(modes) == names(faultCasesOfOrder(rotors, 2));
    (single ? allSingle_ : dbl ? allDouble_ : list_)->setChecked(true);
    listText_->setText(QString::fromStdString(faultListText(modes)));
    for (int r = 0; r < rotors; ++r) {
        const FaultCase single{{RotorFault{r, 0.0}}};
        rotorBoxes_[static_cast<std::size_t>(r)]->setChecked(std::find(modes.begin(), modes.end(), single) !=
                                                             modes.end());
    }
    fmea_->setChecked(!block.rotorFailureProbability.empty());
    probabilities_->setRowCount(rotors);
    QStringList rowNames;
    for (int r = 0; r < rotors; ++r) {
        rowNames << QStringLiteral("M%1").arg(r + 1);
        const double p = r < static_cast<int>(block.rotorFailureProbability.size())
                             ? block.rotorFailureProbability[static_cast<std::size_t>(r)]
                             : 0.01;
        auto* item = probabilities_->item(r, 0);
        if (!item) probabilities_->setItem(r, 0, item = new QTableWidgetItem);
        item->setText(QString::number(p, 'g', 10));
    }
    probabilities_->setVerticalHeaderLabels(rowNames);
    minimumProbability_->setText(QString::number(block.minimumModeProbability, 'g', 10));
    rspRounds_->setValue(block.rspStarMaxRounds);
    wrenchModel_->setCurrentIndex(wrenchModel_->findData(static_cast<int>(block.settings.wrenchModel)));
    const planning::PlannerAerodynamics& air = block.settings.aerodynamics;
    planInAir_->setChecked(air.enabled);
    QStringList winds;
    for (const Eigen::Vector3d& w : air.designWinds_mps)
        winds << QStringLiteral("%1,%2,%3").arg(w.x(), 0, 'g', 10).arg(w.y(), 0, 'g', 10).arg(w.z(), 0, 'g', 10);
    designWinds_->setText(winds.join(QStringLiteral("; ")));
    designWinds_->setEnabled(air.enabled);
    const planning::ContingencyRequirementBlock contingency =
        block.requireContingency.value_or(planning::ContingencyRequirementBlock{});
    requireContingency_->setChecked(contingency.enabled);
    contingencyStep_->setText(QString::number(contingency.step_s, 'g', 10));
    contingencyStep_->setEnabled(contingency.enabled);
    contingencyDetection_->setEnabled(contingency.enabled);
    if (contingency.detection.empty()) {
        contingencyDetection_->combo()->setCurrentIndex(contingencyDetection_->combo()->findData(QString()));
    } else {
        try {
            contingencyDetection_->setSettings(sim::parseDetection(contingency.detection, "detection"));
        } catch (const Error&) {
        }
    }
    refreshing_ = false;
}

QString PlannerSettingsForm::setRequireContingency(bool enabled, double step_s, const std::string& detection) {
    planning::PlannerBlock block = document_->plannerOrDefault();
    planning::ContingencyRequirementBlock c =
        block.requireContingency.value_or(planning::ContingencyRequirementBlock{});
    c.enabled = enabled;
    c.step_s = step_s;
    if (c.detection != detection) c.detectionDelay_s.reset();  // a given delay belongs to its detector
    c.detection = detection;
    if (block.requireContingency == c && document_->project().planner) {
        refresh();
        return {};
    }
    try {
        planning::validateContingencyRequirementBlock(c, "planner.require_contingency");
        if (!detection.empty()) (void)sim::parseDetection(detection, "planner.require_contingency.detection");
    } catch (const Error& e) {
        const QString m = QString::fromStdString(e.what());
        report(m);
        refresh();
        return m;
    }
    block.requireContingency = c;
    const QString text = enabled ? tr("Contingency-ready plans, grid step %1 s").arg(step_s)
                                 : tr("Plans without the contingency requirement");
    const QString m = document_->editPlanner(block, text).message();
    report(m);
    refresh();
    return m;
}

PlannerSettingsForm::ModeChoice PlannerSettingsForm::modeChoice() const {
    return allSingle_->isChecked() ? AllSingle : allDouble_->isChecked() ? AllDouble : List;
}

QString PlannerSettingsForm::applyPlanner(const std::vector<std::string>& modes,
                                          const std::vector<double>& probabilities, double minimumProbability,
                                          int rounds, const QString& text) {
    planning::PlannerBlock block = document_->plannerOrDefault();
    block.modes = modes;
    block.rotorFailureProbability = probabilities;
    block.minimumModeProbability = minimumProbability;
    block.rspStarMaxRounds = rounds;
    if (document_->project().planner && block == *document_->project().planner) {
        report({});
        return {};
    }
    if (rounds < 1) {
        const QString m = tr("planner.rsp_star_max_rounds: must be at least 1, got %1").arg(rounds);
        report(m);
        refresh();
        return m;
    }
    const QString m = document_->editPlanner(block, text).message();
    report(m);
    if (!m.isEmpty()) refresh();
    return m;
}

QString PlannerSettingsForm::setModeChoice(ModeChoice choice, const QString& listText) {
    const planning::PlannerBlock block = document_->plannerOrDefault();
    const int rotors = document_->airframe().rotorCount();
    std::vector<FaultCase> modes;
    QString text;
    try {
        if (choice == AllSingle) {
            modes = faultCasesOfOrder(rotors, 1);
            text = tr("Fault modes: all single faults");
        } else if (choice == AllDouble) {
            modes = faultCasesOfOrder(rotors, 2);
            text = tr("Fault modes: all double faults");
        } else {
            modes = parseFaultList(listText.toStdString(), rotors);
            text = tr("Fault modes: %1").arg(QString::fromStdString(faultListText(modes)));
        }
    } catch (const Error& e) {
        const QString m = QString::fromStdString(e.what());
        report(m);
        refresh();
        return m;
    }
    return applyPlanner(specsOf(modes), block.rotorFailureProbability, block.minimumModeProbability,
                        block.rspStarMaxRounds, text);
}

void PlannerSettingsForm::applyListText() {
    if (refreshing_) return;
    const QString current = QString::fromStdString(faultListText([&] {
        try {
            const auto block = document_->plannerOrDefault();
            const int rotors = document_->airframe().rotorCount();
            return block.modes.empty() ? faultCasesOfOrder(rotors, 1) : planning::plannerModes(block, rotors);
        } catch (const Error&) {
            return std::vector<FaultCase>{};
        }
    }()));
    if (listText_->text().trimmed() == current) return;  // focus left without a change
    setModeChoice(List, listText_->text());
}

QString PlannerSettingsForm::setFailureProbabilities(const std::vector<double>& perRotor,
                                                     double minimumModeProbability) {
    const planning::PlannerBlock block = document_->plannerOrDefault();
    return applyPlanner(block.modes, perRotor, minimumModeProbability, block.rspStarMaxRounds,
                        perRotor.empty()
                            ? tr("No failure probabilities")
                            : tr("Failure probabilities, minimum mode probability %1").arg(minimumModeProbability));
}

void PlannerSettingsForm::applyProbabilityFields() {
    if (refreshing_) return;
    std::vector<double> p;
    if (fmea_->isChecked()) {
        for (int r = 0; r < probabilities_->rowCount(); ++r) {
            const QString text = probabilities_->item(r, 0) ? probabilities_->item(r, 0)->text().trimmed() : QString();
            bool ok = false;
            const double v = text.toDouble(&ok);
            if (!ok || !(v >= 0 && v <= 1)) {
                report(tr("planner.rotor_failure_probability[%1] (M%2): '%3' must be a probability in [0, 1]")
                           .arg(r)
                           .arg(r + 1)
                           .arg(text));
                refresh();
                return;
            }
            p.push_back(v);
        }
    }
    const QString text = minimumProbability_->text().trimmed();
    bool ok = false;
    const double minimum = text.toDouble(&ok);
    if (!ok || !(minimum >= 0 && minimum <= 1)) {
        report(tr("planner.minimum_mode_probability: '%1' must be a probability in [0, 1]").arg(text));
        refresh();
        return;
    }
    setFailureProbabilities(p, minimum);
}

QString PlannerSettingsForm::setRspStarMaxRounds(int rounds) {
    const planning::PlannerBlock block = document_->plannerOrDefault();
    return applyPlanner(block.modes, block.rotorFailureProbability, block.minimumModeProbability, rounds,
                        tr("RSP* max rounds %1").arg(rounds));
}

QString PlannerSettingsForm::setWrenchModel(planning::WrenchModel model) {
    planning::PlannerBlock block = document_->plannerOrDefault();
    if (block.settings.wrenchModel == model && document_->project().planner) {
        refresh();
        return {};
    }
    block.settings.wrenchModel = model;
    const QString m =
        document_->editPlanner(block, tr("Wrench model: %1").arg(QLatin1String(planning::wrenchModelName(model))))
            .message();
    report(m);
    refresh();
    return m;
}

QString PlannerSettingsForm::setPlannerAir(bool enabled, const std::vector<Eigen::Vector3d>& designWinds_mps) {
    planning::PlannerBlock block = document_->plannerOrDefault();
    planning::PlannerAerodynamics air = block.settings.aerodynamics;
    air.enabled = enabled;
    air.designWinds_mps = enabled ? designWinds_mps : std::vector<Eigen::Vector3d>{};
    if (block.settings.aerodynamics == air && document_->project().planner) {
        refresh();
        return {};
    }
    block.settings.aerodynamics = air;
    const QString text = !enabled                  ? tr("Planner in the vacuum")
                         : designWinds_mps.empty() ? tr("Planner with drag, calm air")
                                                   : tr("Planner with drag, %n design wind(s)", nullptr,
                                                        static_cast<int>(designWinds_mps.size()));
    const QString m = document_->editPlanner(block, text).message();
    report(m);
    refresh();
    return m;
}

planning::WrenchModel PlannerSettingsForm::wrenchModel() const {
    return static_cast<planning::WrenchModel>(wrenchModel_->currentData().toInt());
}

void PlannerSettingsForm::setFixedTime(std::optional<double> t_s) {
    (t_s ? fixedTimeButton_ : minimumTime_)->setChecked(true);
    if (t_s) fixedTime_->setText(QString::number(*t_s, 'g', 10));
}

void PlannerSettingsForm::setBothModels(bool on) { bothModels_->setChecked(on); }
bool PlannerSettingsForm::bothModels() const { return bothModels_->isChecked(); }

QString PlannerSettingsForm::fillRequest(PlanRequest& request) const {
    if (fixedTimeButton_->isChecked()) {
        bool ok = false;
        const double t = fixedTime_->text().trimmed().toDouble(&ok);
        if (!ok || !std::isfinite(t) || !(t > 0))
            return tr("fixed time: '%1' must be a positive number of seconds").arg(fixedTime_->text());
        request.fixedTime_s = t;
    } else {
        request.fixedTime_s.reset();
    }
    request.bothModels = bothModels_->isChecked();
    return {};
}

}  // namespace mavrisk::widgets
