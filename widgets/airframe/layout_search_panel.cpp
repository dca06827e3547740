#include "widgets/airframe/layout_search_panel.h"

#include <QChart>
#include <QChartView>
#include <QCheckBox>
#include <QComboBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QScatterSeries>
#include <QSpinBox>
#include <QSplitter>
#include <QTableWidget>
#include <QVBoxLayout>
#include <QValueAxis>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/base/errors.h"
#include "studio/background_job.h"
#include "studio/document.h"

namespace mavrisk::widgets {

namespace {

QTableWidgetItem* cell(const QString& text, const QVariant& value = {}) {
    auto* item = new QTableWidgetItem(text);
    item->setFlags(Qt::ItemIsSelectable | Qt::ItemIsEnabled);
    if (value.isValid()) {
        item->setData(Qt::UserRole, value);
        item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
    }
    return item;
}
QTableWidgetItem* number(double v, const char* spec) {
    char buf[64];
    std::snprintf(buf, sizeof buf, spec, std::abs(v) < 5e-13 ? 0.0 : v);
    return cell(QString::fromLatin1(buf), v);
}

// "0, 10,20" -> {0, 10, 20}; the message names the field and the item.
std::optional<std::vector<double>> parseDegrees(const QString& field, const QString& text, QString* message) {
    std::vector<double> values;
    const QStringList items = text.split(QLatin1Char(','));
    for (int i = 0; i < items.size(); ++i) {
        bool ok = false;
        const double v = items[i].trimmed().toDouble(&ok);
        if (!ok) {
            *message = QObject::tr("%1: item %2 '%3' is not a number of degrees")
                           .arg(field)
                           .arg(i + 1)
                           .arg(items[i].trimmed());
            return std::nullopt;
        }
        values.push_back(v);
    }
    return values;
}

}  // namespace

LayoutSearchPanel::LayoutSearchPanel(studio::Document* document, QWidget* parent)
    : QWidget(parent), document_(document), job_(new Job(this)) {
    rotors_ = new QSpinBox;
    rotors_->setRange(search::kMinRotors, search::kMaxRotors);
    rotors_->setObjectName(QStringLiteral("searchRotors"));
    spins_ = new QComboBox;
    spins_->setEditable(true);
    spins_->addItems({QStringLiteral("all"), QStringLiteral("balanced")});
    spins_->setToolTip(
        tr("all: every spin string, one per symmetry class; balanced: as many P as N; or strings "
           "of P (counter-clockwise) and N (clockwise) separated by commas, scored as written"));
    offsets_ = new QLineEdit(QStringLiteral("0"));
    offsets_->setToolTip(
        tr("Arm-angle offsets [deg], comma-separated: the arm pairs (1,2), (3,4), ... closer by "
           "this angle (even rotor counts)"));
    cants_ = new QLineEdit(QStringLiteral("0"));
    cants_->setToolTip(tr("Cants [deg]: thrust-axis tilt in the arm's vertical plane, > 0 away from the centre"));
    dihedrals_ = new QLineEdit(QStringLiteral("0"));
    dihedrals_->setToolTip(tr("Dihedrals [deg]: arm rise angle; the rotor axis stays perpendicular to the arm"));
    armLength_ = new QLineEdit;
    armLength_->setPlaceholderText(tr("the project's mean rotor distance"));
    maxOrder_ = new QSpinBox;
    maxOrder_->setRange(1, search::kMaxRotors);
    maxOrder_->setValue(2);
    wrench_ = new QComboBox;
    wrench_->addItem(tr("4-D (the paper's: T, torques)"), static_cast<int>(WrenchModel::Planar4D));
    wrench_->addItem(tr("6-D (with the lateral forces)"), static_cast<int>(WrenchModel::Full6D));
    wrench_->setToolTip(
        tr("6-D keeps the lateral thrust of canted and dihedral rotors at zero too; on planar "
           "frames both models agree"));
    showAll_ = new QCheckBox(tr("Every layout, not only the Pareto front"));

    auto* form = new QFormLayout;
    form->addRow(tr("Rotors"), rotors_);
    form->addRow(tr("Spin strings"), spins_);
    form->addRow(tr("Arm offsets [deg]"), offsets_);
    form->addRow(tr("Cants [deg]"), cants_);
    form->addRow(tr("Dihedrals [deg]"), dihedrals_);
    form->addRow(tr("Arm length [m]"), armLength_);
    form->addRow(tr("Faults up to order"), maxOrder_);
    form->addRow(tr("Wrench model"), wrench_);

    runButton_ = new QPushButton(tr("Run"));
    cancelButton_ = new QPushButton(tr("Cancel"));
    applyButton_ = new QPushButton(tr("Apply layout"));
    applyButton_->setToolTip(tr("Replace the project's airframe with the selected layout (one undoable step)"));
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
    table_->setHorizontalHeaderLabels({tr("Rank"), tr("Spins"), tr("Offset\n[deg]"), tr("Cant\n[deg]"),
                                       tr("Dihedral\n[deg]"), tr("Worst single\nmargin"), tr("Worst\nfault"),
                                       tr("Doubles\ncontrollable [%]"), tr("Doubles\nstabilizable [%]"),
                                       tr("Mean\nmargin"), tr("Max thrust\n[N]")});
    table_->horizontalHeaderItem(WorstSingle)
        ->setToolTip(tr("Smallest hover margin over the single faults, N and N m mixed (eq. 31); < 0: hover lost"));
    table_->horizontalHeaderItem(MaxThrust)->setToolTip(tr("Largest pure thrust of the healthy admissible set"));
    table_->setSelectionBehavior(QAbstractItemView::SelectRows);
    table_->setSelectionMode(QAbstractItemView::SingleSelection);
    table_->verticalHeader()->setVisible(false);
    table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);

    auto* chart = new QChart;
    chart->setAnimationOptions(QChart::NoAnimation);
    chart->legend()->setAlignment(Qt::AlignBottom);
    chart->setMargins(QMargins(2, 2, 2, 2));
    otherSeries_ = new QScatterSeries;
    otherSeries_->setName(tr("dominated"));
    otherSeries_->setMarkerSize(7);
    otherSeries_->setColor(QColor("#9a9a9a"));
    otherSeries_->setBorderColor(QColor("#9a9a9a"));
    frontSeries_ = new QScatterSeries;
    frontSeries_->setName(tr("Pareto front"));
    frontSeries_->setMarkerSize(10);
    frontSeries_->setColor(QColor("#d62728"));
    frontSeries_->setBorderColor(QColor("#7f1010"));
    chart->addSeries(otherSeries_);
    chart->addSeries(frontSeries_);
    xAxis_ = new QValueAxis;
    xAxis_->setTitleText(tr("worst single-fault margin [N, N m]"));
    yAxis_ = new QValueAxis;
    yAxis_->setTitleText(tr("doubles controllable [%]"));
    QFont small = xAxis_->titleFont();
    small.setPointSizeF(8);
    for (QValueAxis* axis : {xAxis_, yAxis_}) {
        axis->setTitleFont(small);
        axis->setLabelsFont(small);
    }
    chart->legend()->setFont(small);
    chart->addAxis(xAxis_, Qt::AlignBottom);
    chart->addAxis(yAxis_, Qt::AlignLeft);
    for (QScatterSeries* s : {otherSeries_, frontSeries_}) {
        s->attachAxis(xAxis_);
        s->attachAxis(yAxis_);
    }
    chartView_ = new QChartView(chart);
    chartView_->setRenderHint(QPainter::Antialiasing);
    chartView_->setMinimumSize(300, 220);

    // Settings on the left, the table and the plot beside them (the dock is wide and low).
    auto* settingsBox = new QWidget;
    settingsBox->setMaximumWidth(360);
    auto* settingsLayout = new QVBoxLayout(settingsBox);
    settingsLayout->setContentsMargins(0, 0, 0, 0);
    settingsLayout->addLayout(form);
    settingsLayout->addLayout(buttons);
    settingsLayout->addWidget(progress_);
    settingsLayout->addWidget(showAll_);
    settingsLayout->addWidget(message_);
    settingsLayout->addStretch(1);
    auto* splitter = new QSplitter(Qt::Horizontal);
    splitter->addWidget(settingsBox);
    splitter->addWidget(table_);
    splitter->addWidget(chartView_);
    splitter->setStretchFactor(0, 0);
    splitter->setStretchFactor(1, 3);
    splitter->setStretchFactor(2, 2);

    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);
    layout->addWidget(splitter);

    connect(runButton_, &QPushButton::clicked, this, [this] { run(); });
    connect(cancelButton_, &QPushButton::clicked, this, [this] { cancel(); });
    connect(applyButton_, &QPushButton::clicked, this, [this] { applySelected(); });
    connect(showAll_, &QCheckBox::toggled, this, [this] { showResult(); });
    connect(table_, &QTableWidget::itemSelectionChanged, this, [this] { updateButtons(); });
    connect(rotors_, &QSpinBox::valueChanged, this, [this](int n) { maxOrder_->setMaximum(n); });
    connect(job_, &studio::JobSignals::progressChanged, this, [this](double fraction, const QString& stage) {
        if (cancelled_) return;  // the cancel message stays until the worker has stopped
        progress_->setValue(static_cast<int>(std::lround(1000 * fraction)));
        setMessage(tr("Searching: %1").arg(stage));
    });
    connect(job_, &studio::JobSignals::busyChanged, this, [this] { updateButtons(); });
    job_->setOnFinished([this](const auto& outcome) { onFinished(outcome); });
    connect(document_, &studio::Document::projectReplaced, this, [this] { takeProjectDefaults(); });
    connect(document_, &studio::Document::projectChanged, this, [this] {
        if (applied_ && document_->airframe() != *applied_) {
            applied_.reset();
            setMessage({});
        }
    });
    takeProjectDefaults();
    updateButtons();
}

LayoutSearchPanel::~LayoutSearchPanel() { job_->cancelAndWait(); }

void LayoutSearchPanel::takeProjectDefaults() {
    rotors_->setValue(std::clamp(document_->airframe().rotorCount(), search::kMinRotors, search::kMaxRotors));
}

void LayoutSearchPanel::setRotorCount(int n) { rotors_->setValue(n); }
void LayoutSearchPanel::setSpins(const QString& text) { spins_->setCurrentText(text); }
void LayoutSearchPanel::setGrids(const QString& armOffsets, const QString& cants, const QString& dihedrals) {
    offsets_->setText(armOffsets);
    cants_->setText(cants);
    dihedrals_->setText(dihedrals);
}
void LayoutSearchPanel::setArmLength(const QString& metres) { armLength_->setText(metres); }
void LayoutSearchPanel::setMaxFaultOrder(int k) { maxOrder_->setValue(k); }
void LayoutSearchPanel::setShowAll(bool all) { showAll_->setChecked(all); }
void LayoutSearchPanel::setWrenchModel(WrenchModel model) {
    wrench_->setCurrentIndex(wrench_->findData(static_cast<int>(model)));
}
QString LayoutSearchPanel::message() const { return message_->text(); }
bool LayoutSearchPanel::isRunning() const { return job_->isBusy(); }

std::optional<search::SearchSettings> LayoutSearchPanel::settings(QString* message) const {
    search::SearchSettings s;
    s.rotorCount = rotors_->value();
    const QString spins = spins_->currentText().trimmed();
    if (spins == QLatin1String("all")) {
        s.spins = search::SpinSelection::All;
    } else if (spins == QLatin1String("balanced")) {
        s.spins = search::SpinSelection::Balanced;
    } else {
        s.spins = search::SpinSelection::Given;
        for (const QString& g : spins.split(QLatin1Char(',')))
            s.givenSpins.push_back(g.trimmed().toUpper().toStdString());
    }
    const auto offsets = parseDegrees(tr("Arm-angle offsets"), offsets_->text(), message);
    if (!offsets) return std::nullopt;
    const auto cants = parseDegrees(tr("Cants"), cants_->text(), message);
    if (!cants) return std::nullopt;
    const auto dihedrals = parseDegrees(tr("Dihedrals"), dihedrals_->text(), message);
    if (!dihedrals) return std::nullopt;
    s.armOffsets_deg = *offsets;
    s.cants_deg = *cants;
    s.dihedrals_deg = *dihedrals;
    s.maxFaultOrder = maxOrder_->value();
    s.controllability.wrench = static_cast<WrenchModel>(wrench_->currentData().toInt());
    try {
        s.physics = search::physicalParametersFrom(document_->airframe());
        s.physics.baseName = document_->project().name;
        if (!armLength_->text().trimmed().isEmpty()) {
            bool ok = false;
            const double l = armLength_->text().trimmed().toDouble(&ok);
            if (!ok) {
                *message = tr("Arm length: '%1' is not a number of metres").arg(armLength_->text().trimmed());
                return std::nullopt;
            }
            s.physics.armLength_m = l;
        }
        search::validateSearchSettings(s);
    } catch (const ValidationError& e) {
        *message = QString::fromStdString(e.what());
        return std::nullopt;
    }
    return s;
}

bool LayoutSearchPanel::run() {
    QString problem;
    const std::optional<search::SearchSettings> s = settings(&problem);
    if (!s) {
        setMessage(problem);
        return false;
    }
    cancelled_ = false;
    progress_->setValue(0);
    setMessage(tr("Searching…"));
    job_->submit(
        [s = *s](ProgressSink& progress) {
            return std::make_shared<const search::SearchResult>(search::runLayoutSearch(s, &progress));
        },
        true);
    updateButtons();
    return true;
}

void LayoutSearchPanel::cancel() {
    if (!job_->isBusy()) return;
    job_->cancel();
    cancelled_ = true;
    setMessage(tr("Search cancelled; the previous result stays."));
}

void LayoutSearchPanel::onFinished(const studio::JobOutcome<std::shared_ptr<const search::SearchResult>>& outcome) {
    if (!outcome.value) {
        setMessage(tr("Search failed: %1").arg(outcome.error));
        return;
    }
    result_ = *outcome.value;
    progress_->setValue(1000);
    const search::SearchResult& r = *result_;
    const bool sixD = r.settings.controllability.wrench == WrenchModel::Full6D;
    setMessage(tr("%1 layouts in %2 ms, %3 on the Pareto front. Margins in N and N m mixed (eq. 31); %4")
                   .arg(r.candidates.size())
                   .arg(outcome.elapsed_ms, 0, 'f', 0)
                   .arg(r.frontSize)
                   .arg(sixD ? tr("6-D wrench: lateral forces held at zero.")
                             : tr("the 4-D analysis leaves the lateral thrust of tilted rotors out.")));
    showResult();
    emit searchFinished();
}

void LayoutSearchPanel::showResult() {
    table_->setRowCount(0);
    frontSeries_->clear();
    otherSeries_->clear();
    if (!result_) {
        updateButtons();
        return;
    }
    const search::SearchResult& r = *result_;
    const bool doubles = r.settings.maxFaultOrder >= 2;
    // y: the double faults kept controllable [%], or the mean margin without double faults.
    yAxis_->setTitleText(doubles ? tr("doubles controllable [%]") : tr("mean margin [N, N m]"));
    auto yOf = [&](const search::LayoutScores& s) {
        return doubles ? 100 * s.doubleControllableFraction : s.meanMargin;
    };
    double xMin = 0, xMax = 0, yMin = 0, yMax = 0;
    bool first = true;
    QList<QPointF> front, other;
    for (const search::LayoutCandidate& c : r.candidates) {
        const QPointF p(c.scores.worstSingleMargin, yOf(c.scores));
        (c.pareto ? front : other).append(p);
        if (first) {
            xMin = xMax = p.x();
            yMin = yMax = p.y();
            first = false;
        }
        xMin = std::min(xMin, p.x());
        xMax = std::max(xMax, p.x());
        yMin = std::min(yMin, p.y());
        yMax = std::max(yMax, p.y());
    }
    frontSeries_->replace(front);
    otherSeries_->replace(other);
    const double dx = std::max(1e-3, 0.05 * (xMax - xMin)), dy = std::max(1e-3, 0.05 * (yMax - yMin));
    xAxis_->setRange(xMin - dx, xMax + dx);
    xAxis_->applyNiceNumbers();
    if (doubles) {  // percentages: 0..100 with room for the markers, ticks every 20 %
        yAxis_->setTickType(QValueAxis::TicksDynamic);
        yAxis_->setTickAnchor(0);
        yAxis_->setTickInterval(20);
        yAxis_->setLabelFormat(QStringLiteral("%.0f"));
        yAxis_->setRange(-5, 105);
    } else {
        yAxis_->setTickType(QValueAxis::TicksFixed);
        yAxis_->setLabelFormat(QStringLiteral("%.3g"));
        yAxis_->setRange(yMin - dy, yMax + dy);
        yAxis_->applyNiceNumbers();
    }

    const bool all = showAll_->isChecked();
    for (int rank = 1; rank <= static_cast<int>(r.ranking.size()); ++rank) {
        const search::LayoutCandidate& c = r.ranked(rank);
        if (!all && !c.pareto) break;  // the front comes first in the ranking
        const int row = table_->rowCount();
        table_->insertRow(row);
        const search::LayoutScores& s = c.scores;
        table_->setItem(row, Rank,
                        cell(QString::number(c.rank) + (c.pareto ? QStringLiteral(" *") : QString()), c.rank));
        table_->setItem(row, Spins, cell(QString::fromStdString(c.spins)));
        table_->setItem(row, Offset, number(c.geometry.armOffset_deg, "%.1f"));
        table_->setItem(row, Cant, number(c.geometry.cant_deg, "%.1f"));
        table_->setItem(row, Dihedral, number(c.geometry.dihedral_deg, "%.1f"));
        table_->setItem(row, WorstSingle, number(s.worstSingleMargin, "%.4f"));
        table_->setItem(row, WorstFault, cell(QString::fromStdString(s.worstSingleFault)));
        table_->setItem(row, DoubleControllable,
                        doubles ? number(100 * s.doubleControllableFraction, "%.1f") : cell(QStringLiteral("–")));
        table_->setItem(row, DoubleStabilizable,
                        doubles ? number(100 * s.doubleStabilizableFraction, "%.1f") : cell(QStringLiteral("–")));
        table_->setItem(row, MeanMargin, number(s.meanMargin, "%.4f"));
        table_->setItem(row, MaxThrust, number(s.maxThrust_N, "%.2f"));
    }
    if (table_->rowCount() > 0) table_->selectRow(0);
    updateButtons();
}

int LayoutSearchPanel::selectedRank() const {
    const QList<QTableWidgetItem*> items = table_->selectedItems();
    if (items.isEmpty()) return 0;
    const QTableWidgetItem* rank = table_->item(items.front()->row(), Rank);
    return rank ? rank->data(Qt::UserRole).toInt() : 0;
}

QString LayoutSearchPanel::applyRank(int rank) {
    if (!result_ || rank < 1 || rank > static_cast<int>(result_->candidates.size())) {
        const QString m = tr("No layout of rank %1 to apply").arg(rank);
        setMessage(m);
        return m;
    }
    const search::LayoutCandidate& c = result_->ranked(rank);
    Airframe airframe;
    try {
        airframe = search::candidateAirframe(*result_, c);
    } catch (const Error& e) {
        setMessage(QString::fromStdString(e.what()));
        return QString::fromStdString(e.what());
    }
    const QString problem =
        document_
            ->editAirframe(airframe,
                           tr("Apply layout %1 (search rank %2)").arg(QString::fromStdString(c.spins)).arg(rank))
            .message();
    if (!problem.isEmpty()) {
        setMessage(tr("Layout not applied: %1").arg(problem));
        return problem;
    }
    setMessage(tr("Applied %1 (rank %2); Edit > Undo restores the previous airframe.")
                   .arg(QString::fromStdString(airframe.name))
                   .arg(rank));
    applied_ = airframe;
    emit layoutApplied(rank);
    return {};
}

QString LayoutSearchPanel::applySelected() {
    const int rank = selectedRank();
    if (rank == 0) {
        const QString m = tr("Select a layout in the table first");
        setMessage(m);
        return m;
    }
    return applyRank(rank);
}

void LayoutSearchPanel::setMessage(const QString& text) { message_->setText(text); }

void LayoutSearchPanel::updateButtons() {
    const bool busy = job_->isBusy();
    runButton_->setEnabled(!busy);
    cancelButton_->setEnabled(busy);
    applyButton_->setEnabled(!busy && result_ && selectedRank() > 0);
}

}  // namespace mavrisk::widgets
