#include "widgets/airframe/geometry_optimiser_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QPainter>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QSplitter>
#include <QTableWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/base/errors.h"
#include "studio/background_job.h"
#include "studio/document.h"

namespace mavrisk::widgets {

namespace {

QString optimiserNumber(double v, const char* spec) {
    char buf[64];
    std::snprintf(buf, sizeof buf, spec, std::abs(v) < 5e-13 ? 0.0 : v);
    return QString::fromLatin1(buf);
}

QTableWidgetItem* variableCell(const QString& text, const QVariant& value = {}) {
    auto* item = new QTableWidgetItem(text);
    item->setFlags(Qt::ItemIsSelectable | Qt::ItemIsEnabled);
    if (value.isValid()) {
        item->setData(Qt::UserRole, value);
        item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
    }
    return item;
}

constexpr optimise::VariableKind kOptimisedKinds[] = {
    optimise::VariableKind::Azimuth,  optimise::VariableKind::ArmLength, optimise::VariableKind::Cant,
    optimise::VariableKind::Dihedral, optimise::VariableKind::Height,    optimise::VariableKind::OmegaMax};

}  // namespace

GeometryPreview::GeometryPreview(QWidget* parent) : QWidget(parent) { setMinimumSize(180, 180); }

void GeometryPreview::setLayouts(const Airframe& current, const std::optional<Airframe>& candidate) {
    current_ = current;
    candidate_ = candidate;
    update();
}

void GeometryPreview::paintEvent(QPaintEvent*) {
    QPainter p(this);
    p.setRenderHint(QPainter::Antialiasing);
    p.fillRect(rect(), palette().base());
    double extent = 0.05;
    for (const Airframe* a : {&current_, candidate_ ? &*candidate_ : nullptr})
        if (a)
            for (const Rotor& r : a->rotors) extent = std::max(extent, r.position_m.head<2>().norm());
    const double scale = 0.4 * std::min(width(), height()) / extent;  // pixels per metre
    const QPointF centre(width() / 2.0, height() / 2.0);
    // Body x forward is up on screen, y left is left (as the rotor editor draws it).
    auto screen = [&](const Eigen::Vector3d& v) { return centre + QPointF(-v.y() * scale, -v.x() * scale); };
    auto draw = [&](const Airframe& a, const QColor& colour, bool axes) {
        for (const Rotor& r : a.rotors) {
            const QPointF c = screen(r.position_m);
            p.setPen(QPen(colour, 1.5, axes ? Qt::SolidLine : Qt::DashLine));
            p.drawLine(centre, c);
            p.setBrush(Qt::NoBrush);
            p.drawEllipse(c, 0.12 * extent * scale, 0.12 * extent * scale);
            if (axes) {
                // The lean of the thrust axis: half the largest arm per 45 degrees.
                const Eigen::Vector3d u = r.axis.normalized();
                const double lean_deg = std::acos(std::clamp(u.z(), -1.0, 1.0)) * 180 / M_PI;
                const Eigen::Vector2d h =
                    u.head<2>().norm() > 1e-12 ? Eigen::Vector2d(u.head<2>().normalized()) : Eigen::Vector2d(0, 0);
                const Eigen::Vector3d tip =
                    r.position_m + 0.5 * extent * lean_deg / 45 * Eigen::Vector3d(h.x(), h.y(), 0);
                p.setPen(QPen(colour.darker(140), 2.5));
                p.drawLine(c, screen(tip));
            }
        }
    };
    if (candidate_) draw(*candidate_, QColor("#d62728"), true);
    draw(current_, QColor("#808080"), false);  // dashed, on top: visible where the rotors did not move
    p.setPen(palette().text().color());
    p.drawText(rect().adjusted(4, 4, -4, -4), Qt::AlignLeft | Qt::AlignTop,
               candidate_ ? tr("dashed: current; red: optimum, thick: axis lean") : tr("current layout"));
}

GeometryOptimiserPanel::GeometryOptimiserPanel(studio::Document* document, QWidget* parent)
    : QWidget(parent), document_(document), job_(new Job(this)) {
    auto* varyBox = new QGridLayout;
    int index = 0;
    for (optimise::VariableKind kind : kOptimisedKinds) {
        auto* box = new QCheckBox(QString::fromLatin1(optimise::variableKindName(kind)).replace(QLatin1Char('_'), ' '));
        box->setObjectName(QStringLiteral("vary_") + QString::fromLatin1(optimise::variableKindName(kind)));
        vary_[kind] = box;
        varyBox->addWidget(box, index / 3, index % 3);
        ++index;
    }
    vary_[optimise::VariableKind::Cant]->setToolTip(tr("Tilt of the thrust axis about the arm"));
    vary_[optimise::VariableKind::Dihedral]->setToolTip(tr("Tilt of the motor mount towards the centre"));
    vary_[optimise::VariableKind::Azimuth]->setToolTip(tr("Offset of each arm from its present azimuth"));
    vary_[optimise::VariableKind::Dihedral]->setChecked(true);
    symmetry_ = new QComboBox;
    for (optimise::Symmetry s : {optimise::Symmetry::Alike, optimise::Symmetry::Alternating, optimise::Symmetry::Mirror,
                                 optimise::Symmetry::None})
        symmetry_->addItem(QString::fromLatin1(optimise::symmetryName(s)), static_cast<int>(s));
    symmetry_->setToolTip(
        tr("alike: one value for every rotor; alternating: cant and dihedral +x/-x on odd/even rotors, azimuth "
           "the pair offset; mirror: about the x-z plane; none: a variable per rotor"));
    objective_ = new QComboBox;
    objective_->addItem(tr("worst single-fault margin"), static_cast<int>(optimise::ObjectiveKind::WorstSingle));
    objective_->addItem(tr("worst margin, orders 1..K"), static_cast<int>(optimise::ObjectiveKind::WorstOrder));
    objective_->addItem(tr("expected margin (FMEA), orders 1..K"), static_cast<int>(optimise::ObjectiveKind::Fmea));
    objective_->addItem(tr("least thrust lost, margin at least M"),
                        static_cast<int>(optimise::ObjectiveKind::MinPower));
    order_ = new QSpinBox;
    order_->setRange(1, kMaxRotors);
    order_->setValue(2);
    minMargin_ = new QLineEdit(QStringLiteral("0.001"));
    minMargin_->setToolTip(tr("M of the least-thrust objective [N, N m mixed]"));
    wrench_ = new QComboBox;
    wrench_->addItem(tr("4-D (the paper's: T, torques)"), static_cast<int>(WrenchModel::Planar4D));
    wrench_->addItem(tr("6-D (with the lateral forces)"), static_cast<int>(WrenchModel::Full6D));
    fullActuation_ = new QCheckBox(tr("fully actuated (6-D wrench space)"));
    fullActuation_->setToolTip(tr("6-D only: a fault counts only when every lateral direction stays actuated"));
    propDiameter_ = new QLineEdit;
    propDiameter_->setPlaceholderText(tr("no disc constraint"));
    minThrustRatio_ = new QDoubleSpinBox;
    minThrustRatio_->setRange(0, 1);
    minThrustRatio_->setDecimals(3);
    minThrustRatio_->setSingleStep(0.01);
    starts_ = new QSpinBox;
    starts_->setRange(1, 1024);
    starts_->setValue(8);
    seed_ = new QSpinBox;
    seed_->setRange(0, 1 << 30);
    seed_->setValue(1);

    auto* form = new QFormLayout;
    form->addRow(tr("Vary"), varyBox);
    form->addRow(tr("Symmetry"), symmetry_);
    form->addRow(tr("Objective"), objective_);
    form->addRow(tr("Fault order K"), order_);
    form->addRow(tr("Minimum margin M"), minMargin_);
    form->addRow(tr("Wrench model"), wrench_);
    form->addRow(QString(), fullActuation_);
    form->addRow(tr("Prop diameter [m]"), propDiameter_);
    form->addRow(tr("Min hover thrust ratio"), minThrustRatio_);
    auto* startsRow = new QHBoxLayout;
    startsRow->addWidget(starts_);
    startsRow->addWidget(new QLabel(tr("seed")));
    startsRow->addWidget(seed_);
    form->addRow(tr("Starts"), startsRow);

    runButton_ = new QPushButton(tr("Run"));
    cancelButton_ = new QPushButton(tr("Cancel"));
    applyButton_ = new QPushButton(tr("Apply geometry"));
    applyButton_->setToolTip(tr("Replace the project's rotors with the optimum (one undoable step)"));
    progress_ = new QProgressBar;
    progress_->setRange(0, 1000);
    progress_->setValue(0);
    message_ = new QLabel;
    message_->setWordWrap(true);
    message_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    auto* buttons = new QHBoxLayout;
    buttons->addWidget(runButton_);
    buttons->addWidget(cancelButton_);
    buttons->addWidget(applyButton_);

    table_ = new QTableWidget(0, ColumnCount);
    table_->setHorizontalHeaderLabels({tr("Variable"), tr("Start"), tr("Optimum")});
    table_->verticalHeader()->setVisible(false);
    table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    table_->horizontalHeader()->setStretchLastSection(true);
    summary_ = new QLabel;
    summary_->setWordWrap(true);
    summary_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    auto* resultBox = new QWidget;
    auto* resultLayout = new QVBoxLayout(resultBox);
    resultLayout->setContentsMargins(0, 0, 0, 0);
    resultLayout->addWidget(table_, 1);
    resultLayout->addWidget(summary_);
    preview_ = new GeometryPreview;

    auto* settingsBox = new QWidget;
    settingsBox->setMaximumWidth(400);
    auto* settingsLayout = new QVBoxLayout(settingsBox);
    settingsLayout->setContentsMargins(0, 0, 0, 0);
    settingsLayout->addLayout(form);
    settingsLayout->addLayout(buttons);
    settingsLayout->addWidget(progress_);
    settingsLayout->addWidget(message_);
    settingsLayout->addStretch(1);
    auto* splitter = new QSplitter(Qt::Horizontal);
    splitter->addWidget(settingsBox);
    splitter->addWidget(resultBox);
    splitter->addWidget(preview_);
    splitter->setStretchFactor(0, 0);
    splitter->setStretchFactor(1, 3);
    splitter->setStretchFactor(2, 2);
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);
    layout->addWidget(splitter);

    connect(runButton_, &QPushButton::clicked, this, [this] { run(); });
    connect(cancelButton_, &QPushButton::clicked, this, [this] { cancel(); });
    connect(applyButton_, &QPushButton::clicked, this, [this] { apply(); });
    connect(job_, &studio::JobSignals::progressChanged, this, [this](double fraction, const QString& stage) {
        if (cancelled_) return;  // the cancel message stays until the worker has stopped
        progress_->setValue(static_cast<int>(std::lround(1000 * fraction)));
        setMessage(tr("Optimising: %1").arg(stage));
    });
    connect(job_, &studio::JobSignals::busyChanged, this, [this] { updateButtons(); });
    job_->setOnFinished([this](const auto& outcome) { onFinished(outcome); });
    connect(document_, &studio::Document::projectReplaced, this, [this] { takeProjectDefaults(); });
    connect(document_, &studio::Document::projectChanged, this, [this] {
        preview_->setLayouts(document_->airframe(), preview_->candidate());
        updateButtons();
        emit previewChanged();
    });
    takeProjectDefaults();
    updateButtons();
}

GeometryOptimiserPanel::~GeometryOptimiserPanel() { job_->cancelAndWait(); }

void GeometryOptimiserPanel::takeProjectDefaults() {
    wrench_->setCurrentIndex(wrench_->findData(static_cast<int>(document_->wrenchModel())));
    result_.reset();
    showResult();
}

void GeometryOptimiserPanel::setVaried(const std::vector<optimise::VariableKind>& kinds) {
    for (auto& [kind, box] : vary_) box->setChecked(std::find(kinds.begin(), kinds.end(), kind) != kinds.end());
}
void GeometryOptimiserPanel::setSymmetry(optimise::Symmetry s) {
    symmetry_->setCurrentIndex(symmetry_->findData(static_cast<int>(s)));
}
void GeometryOptimiserPanel::setObjective(optimise::ObjectiveKind objective, int faultOrder, double minMargin) {
    objective_->setCurrentIndex(objective_->findData(static_cast<int>(objective)));
    order_->setValue(faultOrder);
    minMargin_->setText(QString::number(minMargin, 'g', 10));
}
void GeometryOptimiserPanel::setWrenchModel(WrenchModel model, bool fullActuation) {
    wrench_->setCurrentIndex(wrench_->findData(static_cast<int>(model)));
    fullActuation_->setChecked(fullActuation);
}
void GeometryOptimiserPanel::setPropDiameter(const QString& metres) { propDiameter_->setText(metres); }
void GeometryOptimiserPanel::setMinHoverThrustRatio(double ratio) { minThrustRatio_->setValue(ratio); }
void GeometryOptimiserPanel::setStarts(int starts, int seed) {
    starts_->setValue(starts);
    seed_->setValue(seed);
}
QString GeometryOptimiserPanel::message() const { return message_->text(); }
QString GeometryOptimiserPanel::summary() const { return summary_->text(); }
bool GeometryOptimiserPanel::isRunning() const { return job_->isBusy(); }

std::optional<optimise::OptimiseSettings> GeometryOptimiserPanel::settings(QString* message) const {
    optimise::OptimiseSettings s;
    for (optimise::VariableKind kind : kOptimisedKinds)
        if (vary_.at(kind)->isChecked()) s.vary.push_back(kind);
    s.symmetry = static_cast<optimise::Symmetry>(symmetry_->currentData().toInt());
    s.objective = static_cast<optimise::ObjectiveKind>(objective_->currentData().toInt());
    s.faultOrder = s.objective == optimise::ObjectiveKind::WorstSingle ? 1 : order_->value();
    if (s.objective == optimise::ObjectiveKind::MinPower) {
        bool ok = false;
        s.minMargin = minMargin_->text().trimmed().toDouble(&ok);
        if (!ok) {
            *message = tr("Minimum margin: '%1' is not a number").arg(minMargin_->text().trimmed());
            return std::nullopt;
        }
    }
    s.controllability.wrench = static_cast<WrenchModel>(wrench_->currentData().toInt());
    s.fullActuation = fullActuation_->isChecked();
    if (!propDiameter_->text().trimmed().isEmpty()) {
        bool ok = false;
        s.propDiameter_m = propDiameter_->text().trimmed().toDouble(&ok);
        if (!ok) {
            *message = tr("Prop diameter: '%1' is not a number of metres").arg(propDiameter_->text().trimmed());
            return std::nullopt;
        }
    }
    s.minHoverThrustRatio = minThrustRatio_->value();
    s.starts = starts_->value();
    s.seed = static_cast<std::uint64_t>(seed_->value());
    if (s.objective == optimise::ObjectiveKind::Fmea && document_->project().planner)
        s.rotorFailureProbability = document_->project().planner->rotorFailureProbability;
    try {
        (void)optimise::designVariables(document_->airframe(), s);
    } catch (const ValidationError& e) {
        *message = QString::fromStdString(e.what());
        return std::nullopt;
    }
    return s;
}

bool GeometryOptimiserPanel::run() {
    QString problem;
    const std::optional<optimise::OptimiseSettings> s = settings(&problem);
    if (!s) {
        setMessage(problem);
        return false;
    }
    cancelled_ = false;
    progress_->setValue(0);
    setMessage(tr("Optimising…"));
    const Airframe start = document_->airframe();
    job_->submit(
        [s = *s, start](ProgressSink& progress) {
            return std::make_shared<const optimise::OptimiseResult>(
                optimise::runGeometryOptimisation(start, s, &progress));
        },
        true);
    updateButtons();
    return true;
}

void GeometryOptimiserPanel::cancel() {
    if (!job_->isBusy()) return;
    job_->cancel();
    cancelled_ = true;
    setMessage(tr("Optimisation cancelled; the previous result stays."));
}

void GeometryOptimiserPanel::onFinished(
    const studio::JobOutcome<std::shared_ptr<const optimise::OptimiseResult>>& outcome) {
    if (!outcome.value) {
        setMessage(tr("Optimisation failed: %1").arg(outcome.error));
        return;
    }
    result_ = *outcome.value;
    resultStart_ = result_->start.airframe;
    progress_->setValue(1000);
    const optimise::OptimiseResult& r = *result_;
    const optimise::StartRun& best = r.runs[std::size_t(r.bestRun)];
    setMessage(tr("%1, %2 starts, %3 evaluations in %4 ms; best: start %5 (%6).%7")
                   .arg(QString::fromStdString(r.method))
                   .arg(r.runs.size())
                   .arg(r.evaluations)
                   .arg(outcome.elapsed_ms, 0, 'f', 0)
                   .arg(best.index + 1)
                   .arg(QString::fromStdString(best.stop))
                   .arg(r.feasible ? QString()
                                   : tr(" No feasible layout found; the best infeasible one: %1")
                                         .arg(QString::fromStdString(r.optimum.evaluation.infeasibility))));
    showResult();
    emit optimisationFinished();
}

void GeometryOptimiserPanel::showResult() {
    table_->setRowCount(0);
    if (!result_) {
        summary_->clear();
        preview_->setLayouts(document_->airframe(), std::nullopt);
        updateButtons();
        emit previewChanged();
        return;
    }
    const optimise::OptimiseResult& r = *result_;
    for (std::size_t i = 0; i < r.variables.size(); ++i) {
        const optimise::DesignVariable& v = r.variables[i];
        const int row = table_->rowCount();
        table_->insertRow(row);
        table_->setItem(row, Variable,
                        variableCell(QString::fromStdString(v.name) + QStringLiteral(" [") +
                                     QString::fromLatin1(optimise::variableKindUnit(v.kind)) + QStringLiteral("]")));
        table_->setItem(row, Start, variableCell(optimiserNumber(v.start, "%.4f"), v.start));
        table_->setItem(row, Optimum, variableCell(optimiserNumber(r.values[i], "%.4f"), r.values[i]));
    }
    auto line = [](const QString& label, const optimise::ExactAnalysis& a) {
        const optimise::LayoutEvaluation& e = a.evaluation;
        return tr("%1: worst margin %2 (%3), hover thrust ratio %4, %5")
            .arg(label, optimiserNumber(e.worstMargin, "%.4f"), QString::fromStdString(e.worstFault),
                 optimiserNumber(e.hoverThrustRatio, "%.4f"),
                 a.faultTolerant ? tr("fault tolerant") : tr("not fault tolerant"));
    };
    summary_->setText(line(tr("Start"), r.start) + QStringLiteral("\n") + line(tr("Optimum"), r.optimum) +
                      tr("\nExact analysis (as Analyze); margins in N and N m mixed (eq. 31)."));
    preview_->setLayouts(document_->airframe(), r.optimum.airframe);
    updateButtons();
    emit previewChanged();
}

std::optional<Airframe> GeometryOptimiserPanel::previewAirframe() const {
    if (!result_ || !(document_->airframe() == resultStart_)) return std::nullopt;
    return result_->optimum.airframe;
}

QString GeometryOptimiserPanel::apply() {
    if (!result_) {
        const QString m = tr("Run the optimiser first");
        setMessage(m);
        return m;
    }
    if (!(document_->airframe() == resultStart_)) {
        const QString m = tr("The project's airframe changed since the run; run the optimiser again");
        setMessage(m);
        return m;
    }
    const QString problem =
        document_->editAirframe(result_->optimum.airframe, tr("Apply optimised geometry")).message();
    if (!problem.isEmpty()) {
        setMessage(tr("Geometry not applied: %1").arg(problem));
        return problem;
    }
    setMessage(tr("Applied the optimum; Edit > Undo restores the previous airframe."));
    emit geometryApplied();
    return {};
}

void GeometryOptimiserPanel::setMessage(const QString& text) { message_->setText(text); }

void GeometryOptimiserPanel::updateButtons() {
    const bool busy = job_->isBusy();
    runButton_->setEnabled(!busy);
    cancelButton_->setEnabled(busy);
    applyButton_->setEnabled(!busy && result_ && document_->airframe() == resultStart_);
}

}  // namespace mavrisk::widgets
