#include "report/report_content.h"

#include <QAbstractTextDocumentLayout>
#include <QBuffer>
#include <QDateTime>
#include <QDir>
#include <QFileInfo>
#include <QGuiApplication>
#include <QPageSize>
#include <QPainter>
#include <QPdfWriter>
#include <QSaveFile>
#include <QTextBlock>
#include <QTextCursor>
#include <QTextDocument>
#include <QTextTable>
#include <QUrl>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "core/analysis/actuation.h"
#include "core/analysis/controllability.h"
#include "core/analysis/exports.h"
#include "core/analysis/paper_check.h"
#include "core/base/errors.h"
#include "core/base/progress.h"
#include "core/base/table.h"
#include "core/planning/design_tables.h"
#include "core/planning/plan_report.h"
#include "core/project/campaign_json.h"
#include "core/project/contingency_settings.h"
#include "core/project/contingency_store.h"
#include "core/project/design_requests.h"
#include "core/project/project.h"
#include "core/sim/simulation_report.h"
#include "report/report_figures.h"
#include "report/report_html.h"
#include "report/report_plots.h"
#include "studio/document.h"
#include "widgets/common/style.h"
#include "widgets/common/vtk_view.h"
#include "widgets/mission/campaign_map.h"
#include "widgets/mission/contingency_map_view.h"
#include "widgets/mission/path_view.h"
#include "widgets/mission/readiness_map_view.h"
#include "widgets/mission/simulation_plots.h"

namespace mavrisk::report {

using nlohmann::json;

namespace {

const QStringList& headings() {
    static const QStringList h = {
        QStringLiteral("1 Airframe"),
        QStringLiteral("2 Fault table"),
        QStringLiteral("3 Admissible sets"),
        QStringLiteral("4 Planner comparison"),
        QStringLiteral("5 Paths and fault readiness"),
        QStringLiteral("6 Simulation"),
        QStringLiteral("7 Fault campaign"),
        QStringLiteral("8 Contingency"),
        QStringLiteral("9 Comparison with the paper"),
        QStringLiteral("10 Data files"),
    };
    return h;
}

QString esc(const QString& s) { return s.toHtmlEscaped(); }
QString esc(const std::string& s) { return QString::fromStdString(s).toHtmlEscaped(); }

// The engine's number formats (core/base/table.h): one rule for "-0", noise and "—" everywhere.
QString g(double v, int digits = 4) { return QString::fromStdString(generalText(v, digits)); }
QString fx(double v, int decimals) { return QString::fromStdString(fixedText(v, decimals)); }

ReportCell cell(const QString& text) { return ReportCell{text, std::nullopt, QColor()}; }
ReportCell num(double v, const QString& text) { return ReportCell{text, v, QColor()}; }
ReportCell num(double v, int digits = 4) { return num(v, g(v, digits)); }
ReportCell fixedCell(double v, int decimals) { return num(v, fx(v, decimals)); }
ReportCell intCell(int v) { return num(v, QString::number(v)); }
ReportCell coloured(ReportCell c, const QColor& bg) {
    c.background = bg;
    return c;
}

QColor goodColour() { return widgets::style::classBackground(HoverClass::Controllable); }
QColor marginalColour() { return widgets::style::classBackground(HoverClass::Marginal); }
QColor warnColour() { return widgets::style::classBackground(HoverClass::Stabilizable); }
QColor badColour() { return widgets::style::classBackground(HoverClass::Unstable); }

// A core table as the report typesets it: the caption escaped, tones as the report's colours.
ReportTable reportTableOf(const Table& t) {
    ReportTable out;
    out.id = QString::fromStdString(t.id);
    out.caption = esc(t.caption);
    for (const TableColumn& c : t.columns) out.columns << QString::fromStdString(c.header());
    for (const auto& row : t.rows) {
        std::vector<ReportCell> cells;
        for (const TableCell& c : row) {
            ReportCell rc{QString::fromStdString(c.text), c.value, QColor()};
            if (c.tone == CellTone::Good) rc.background = goodColour();
            if (c.tone == CellTone::Bad) rc.background = badColour();
            cells.push_back(rc);
        }
        out.rows.push_back(cells);
    }
    return out;
}

class Builder {
public:
    ReportContent content;

    void heading(const QString& text, bool pageBreak = true) {
        content.blocks.push_back({ReportBlock::Kind::Heading, text, pageBreak ? 1 : 0});
    }
    void subheading(const QString& text) { content.blocks.push_back({ReportBlock::Kind::Subheading, text, 0}); }
    void html(const QString& fragment) { content.blocks.push_back({ReportBlock::Kind::Html, fragment, 0}); }
    void para(const QString& text) { html(QStringLiteral("<p>") + text + QStringLiteral("</p>")); }
    void note(const QString& text) {
        html(QStringLiteral("<p class=\"note\"><i>") + text + QStringLiteral("</i></p>"));
    }
    int table(ReportTable t) {
        const int number = static_cast<int>(content.tables.size()) + 1;
        t.number = number;
        content.tables.push_back(std::move(t));
        content.blocks.push_back({ReportBlock::Kind::Table, QString(), number - 1});
        return number;
    }
    int figure(const QString& id, const QImage& image, const QString& caption, int widthPercent = 100) {
        ReportFigure f{id, caption, image, widthPercent, static_cast<int>(content.figures.size()) + 1};
        content.figures.push_back(f);
        content.blocks.push_back({ReportBlock::Kind::Figure, QString(), f.number - 1});
        return f.number;
    }
    int nextTableNumber() const { return static_cast<int>(content.tables.size()) + 1; }
    int nextFigureNumber() const { return static_cast<int>(content.figures.size()) + 1; }
};

// ---------------------------------------------------------------------------------------------
// 1 Airframe

void airframeSection(Builder& b, const Airframe& a) {
    b.heading(headings()[0]);
    const int fig = b.nextFigureNumber();
    b.para(QStringLiteral("<b>%1</b>: %2 rotors, mass %3 kg, hover thrust m g = %4 N. Figure %5 shows the layout, "
                          "Tables %6 and %7 the parameters, Table %8 the actuation matrix.")
               .arg(esc(a.name))
               .arg(a.rotorCount())
               .arg(g(a.mass_kg))
               .arg(fx(a.hoverThrust_N(), 3))
               .arg(fig)
               .arg(b.nextTableNumber())
               .arg(b.nextTableNumber() + 1)
               .arg(b.nextTableNumber() + 2));
    b.content.summary << QStringLiteral("<b>Airframe:</b> %1, %2 rotors, mass %3 kg, hover thrust m g = %4 N.")
                             .arg(esc(a.name))
                             .arg(a.rotorCount())
                             .arg(g(a.mass_kg))
                             .arg(fx(a.hoverThrust_N(), 3));
    b.figure(QStringLiteral("airframe_layout"), report::paintAirframeLayout(a),
             QStringLiteral("Top view of %1 (body x forward = up, y left = left; scale bar in m): rotor numbers, "
                            "spin directions (arrows; CW blue, CCW orange) and arms.")
                 .arg(esc(a.name)),
             62);

    ReportTable params{QStringLiteral("airframe_parameters"),
                       QStringLiteral("Rigid-body parameters."),
                       {QStringLiteral("quantity"), QStringLiteral("value"), QStringLiteral("unit")}};
    auto row = [&](const QString& q, double v, const QString& unit) {
        params.rows.push_back({cell(q), num(v, 6), cell(unit)});
    };
    row(QStringLiteral("mass m"), a.mass_kg, QStringLiteral("kg"));
    row(QStringLiteral("gravity g"), a.gravity_mps2, QStringLiteral("m/s²"));
    row(QStringLiteral("hover thrust m g"), a.hoverThrust_N(), QStringLiteral("N"));
    row(QStringLiteral("inertia Ixx"), a.inertia_kgm2.x(), QStringLiteral("kg m²"));
    row(QStringLiteral("inertia Iyy"), a.inertia_kgm2.y(), QStringLiteral("kg m²"));
    row(QStringLiteral("inertia Izz"), a.inertia_kgm2.z(), QStringLiteral("kg m²"));
    row(QStringLiteral("rotor inertia I_zzm"), a.rotorInertia_kgm2, QStringLiteral("kg m²"));
    row(QStringLiteral("rotors"), a.rotorCount(), QStringLiteral("–"));
    b.table(params);

    ReportTable rotors{QStringLiteral("rotors"),
                       QStringLiteral("Rotors: position and thrust axis in the body frame, spin seen from above, "
                                      "thrust coefficient k_f (b), drag coefficient k_m (d), speed limit, capacity θ "
                                      "and the largest thrust k_f θ ω_max²."),
                       {QStringLiteral("rotor"), QStringLiteral("x [m]"), QStringLiteral("y [m]"),
                        QStringLiteral("z [m]"), QStringLiteral("axis [–]"), QStringLiteral("spin"),
                        QStringLiteral("k_f [N s²/rad²]"), QStringLiteral("k_m [N m s²/rad²]"),
                        QStringLiteral("ω_max [rad/s]"), QStringLiteral("θ [–]"), QStringLiteral("max thrust [N]")}};
    for (int i = 0; i < a.rotorCount(); ++i) {
        const Rotor& r = a.rotors[i];
        const Eigen::Vector3d ax = r.axis.normalized();
        rotors.rows.push_back(
            {intCell(i + 1), fixedCell(r.position_m.x(), 4), fixedCell(r.position_m.y(), 4),
             fixedCell(r.position_m.z(), 4),
             cell(QStringLiteral("%1, %2, %3").arg(fx(ax.x(), 3), fx(ax.y(), 3), fx(ax.z(), 3))),
             cell(QString::fromLatin1(spinName(r.spin))), num(r.thrustCoefficient, 5), num(r.dragCoefficient, 5),
             num(r.omegaMax_radps, 5), num(r.capacity, 3),
             num(r.effectiveThrustCoefficient() * r.capacity * r.omegaMax_radps * r.omegaMax_radps, 4)});
    }
    b.table(rotors);

    const ActuationMatrix A = actuationMatrix(a);
    ReportTable act{QStringLiteral("actuation_matrix"),
                    QStringLiteral("Actuation matrix A of u = [T, τx, τy, τz] = A Ω_s (eq. 1), Ω_s the squared rotor "
                                   "speeds [rad²/s²]; column i belongs to rotor i."),
                    {QStringLiteral("row"), QStringLiteral("unit")}};
    for (int i = 0; i < a.rotorCount(); ++i) act.columns << QStringLiteral("rotor %1").arg(i + 1);
    const QString rowNames[4] = {QStringLiteral("T"), QStringLiteral("τx"), QStringLiteral("τy"), QStringLiteral("τz")};
    for (int r = 0; r < 4; ++r) {
        std::vector<ReportCell> cells = {cell(rowNames[r]),
                                         cell(r == 0 ? QStringLiteral("N s²/rad²") : QStringLiteral("N m s²/rad²"))};
        // Rounding leaves ~1e-22 where the geometry gives an exact 0 (an axis-aligned arm): print 0.
        const double zero = 1e-12 * A.row(r).cwiseAbs().maxCoeff();
        for (int c = 0; c < a.rotorCount(); ++c) cells.push_back(num(std::abs(A(r, c)) <= zero ? 0.0 : A(r, c), 4));
        act.rows.push_back(cells);
    }
    b.table(act);
}

// ---------------------------------------------------------------------------------------------
// 2 Fault table

QString classLabel(HoverClass c) { return QString::fromLatin1(hoverClassName(c)); }

// The wrench model of the fault table (docs/wrench-6d.md): under 6d what is analysed, under 4d on a frame
// with tilted axes the lateral force the model neglects at the hover solution.
void wrenchModelParagraph(Builder& b, const Airframe& a, const FaultTable& table) {
    if (table.cases.empty()) return;
    const HoverAnalysis& healthy = table.cases.front();
    if (table.wrench == WrenchModel::Full6D) {
        b.para(QStringLiteral(
                   "<b>Wrench model: 6-D.</b> The analysis uses u = [T, τx, τy, τz, Fx, Fy] with u_ref = [m g, 0, 0, "
                   "0, 0, 0]: hover must also hold the body-frame lateral forces of the rotors at zero. Classes, "
                   "margins and facets are those of the admissible set in the wrench space the rotors actuate "
                   "(dimension %1 here; a lateral direction no rotor produces is left to attitude as in the "
                   "paper's model), and the yaw-free test keeps the lateral rows. e_p lists its lateral "
                   "components e_Fx, e_Fy in the fault table. The pictures of Section 3 show the 4-D set.")
                   .arg(healthy.wrenchDimension));
        b.content.summary << QStringLiteral(
                                 "<b>Wrench model:</b> 6-D (lateral forces held at zero; wrench space of "
                                 "dimension %1).")
                                 .arg(healthy.wrenchDimension);
        return;
    }
    if (!table.tiltedAxes) return;
    const HoverAnalysis* largest = &healthy;
    for (const HoverAnalysis& h : table.cases)
        if (h.lateralForce_N.norm() > largest->lateralForce_N.norm()) largest = &h;
    QString text = QStringLiteral(
                       "<b>Neglected lateral force.</b> Some rotor axes are tilted, and the 4-D model (the paper's u "
                       "= [T, τx, τy, τz]) leaves out their lateral thrust. At the hover solution Ω* of the healthy "
                       "case the rotors push |F_xy| = %1 N sideways (%2 % of m g = %3 N)")
                       .arg(fx(healthy.lateralForce_N.norm(), 4))
                       .arg(fx(100 * healthy.lateralForceFraction, 2))
                       .arg(fx(a.hoverThrust_N(), 3));
    if (a.rotorCount() > 4)
        text += QStringLiteral(
                    "; Ω* is not unique beyond 4 rotors, and the smallest over all hover solutions is %1 N "
                    "(%2 %)")
                    .arg(fx(healthy.minimumLateralForce_N, 4))
                    .arg(fx(100 * healthy.minimumLateralForceFraction, 2));
    if (largest != &healthy)
        text += QStringLiteral("; the largest over the cases of the table is %1 N (%2)")
                    .arg(fx(largest->lateralForce_N.norm(), 4))
                    .arg(QString::fromStdString(largest->fault.name()));
    text += QStringLiteral(
        ". The 6-D wrench model (project analysis block <code>\"wrench\": \"6d\"</code>) requires "
        "F_x = F_y = 0.");
    b.para(text);
    b.content.summary << QStringLiteral(
                             "<b>Neglected lateral force</b> (tilted axes, 4-D model): %1 N (%2 % of m g) "
                             "at the healthy hover solution.")
                             .arg(fx(healthy.lateralForce_N.norm(), 4))
                             .arg(fx(100 * healthy.lateralForceFraction, 2));
}

void faultSection(Builder& b, const Airframe& a, const FaultTable& table, const ControllabilitySettings& settings) {
    b.heading(headings()[1]);
    const int maxOrder = table.summary.empty() ? 0 : table.summary.back().order;
    b.para(QStringLiteral(
               "Hover controllability after rotor failures up to order %1 (Sec. 3.2, eq. 31): a case is "
               "<b>controllable</b> when u_ref = [m g, 0, 0, 0] is reachable (e_p = 0) with a margin, "
               "<b>marginal</b> when it is reachable only on the boundary of the admissible set (margin at most "
               "%2), <b>stabilizable</b> when only the yaw torque is lost (e_p ≠ 0 but the yaw-free residual is 0) "
               "and <b>unstable</b> otherwise; stabilizable and unstable together have lost controllability. The "
               "margin is the signed distance of u_ref to the boundary of the admissible set (> 0 inside; mixed "
               "N / N m units of eq. 31), the available control authority index (ACAI) of Du, Quan and Cai "
               "(arXiv 1307.0276). A marginal hover cannot reject any disturbance in its weak direction: the paper "
               "counts it as controllable (its classification, the paper class, looks at e_p only), the "
               "controllability literature does not. e_p = u_ref − A diag(θ) Ω* (eq. 31 sign; the paper prints "
               "−e_p).")
               .arg(maxOrder)
               .arg(settings.marginTolerance * std::max(1.0, hoverWrench(a).norm()), 0, 'g', 2));
    wrenchModelParagraph(b, a, table);
    ReportTable summary{
        QStringLiteral("fault_summary"),
        QStringLiteral("Summary per fault order: counts and percentages of the cases of that order."),
        {QStringLiteral("order"), QStringLiteral("cases"), QStringLiteral("controllable"),
         QStringLiteral("controllable [%]"), QStringLiteral("marginal"), QStringLiteral("marginal [%]"),
         QStringLiteral("stabilizable"), QStringLiteral("stabilizable [%]"), QStringLiteral("unstable"),
         QStringLiteral("unstable [%]"), QStringLiteral("lost controllability"), QStringLiteral("lost [%]")}};
    QStringList orders;
    for (const OrderSummary& s : table.summary)
        if (s.order > 0)
            orders << QStringLiteral(
                          "%1 of %2 %3 faults controllable (%4 %), %5 marginal, controllability lost in %6 %")
                          .arg(s.controllable)
                          .arg(s.cases)
                          .arg(s.order == 1 ? QStringLiteral("single") : QStringLiteral("order-%1").arg(s.order))
                          .arg(fx(s.percent(s.controllable), 1))
                          .arg(s.marginal)
                          .arg(fx(s.percent(s.stabilizable + s.unstable), 1));
    b.content.summary << QStringLiteral("<b>Fault table:</b> %1.").arg(orders.join(QStringLiteral("; ")));
    for (const OrderSummary& s : table.summary) {
        const int lost = s.stabilizable + s.unstable;
        summary.rows.push_back({intCell(s.order), intCell(s.cases), coloured(intCell(s.controllable), goodColour()),
                                coloured(fixedCell(s.percent(s.controllable), 1), goodColour()),
                                coloured(intCell(s.marginal), marginalColour()),
                                coloured(fixedCell(s.percent(s.marginal), 1), marginalColour()),
                                coloured(intCell(s.stabilizable), warnColour()),
                                coloured(fixedCell(s.percent(s.stabilizable), 1), warnColour()),
                                coloured(intCell(s.unstable), badColour()),
                                coloured(fixedCell(s.percent(s.unstable), 1), badColour()), intCell(lost),
                                fixedCell(s.percent(lost), 1)});
    }
    b.table(summary);

    ReportTable cases{
        QStringLiteral("fault_table"),
        QStringLiteral("Fault table: every case up to order %1, rows coloured by class (green "
                       "controllable, violet marginal, yellow stabilizable, red unstable); the paper "
                       "class is the paper's classification by e_p alone.")
            .arg(maxOrder),
        {QStringLiteral("fault"), QStringLiteral("order"), QStringLiteral("class"), QStringLiteral("margin [N | N m]"),
         QStringLiteral("facets"), QStringLiteral("e_T [N]"), QStringLiteral("e_τx [N m]"),
         QStringLiteral("e_τy [N m]"), QStringLiteral("e_τz [N m]"), QStringLiteral("paper class")}};
    const bool sixD = table.wrench == WrenchModel::Full6D;
    if (sixD) {
        cases.columns.insert(9, QStringLiteral("e_Fx [N]"));
        cases.columns.insert(10, QStringLiteral("e_Fy [N]"));
    }
    for (const HoverAnalysis& h : table.cases) {
        const QColor bg = widgets::style::classBackground(h.hoverClass);
        std::vector<ReportCell> row = {cell(QString::fromStdString(h.fault.name())), intCell(h.fault.order()),
                                       cell(classLabel(h.hoverClass)),
                                       num(h.margin, h.margin == 0 ? "0" : fx(h.margin, 4)), intCell(h.facets)};
        for (int k = 0; k < 4; ++k) row.push_back(fixedCell(h.ep[k], 4));
        if (sixD)
            for (int k = 0; k < 2; ++k) row.push_back(fixedCell(h.epLateral[k], 4));
        row.push_back(cell(classLabel(h.paperClass)));
        for (ReportCell& c : row) c.background = bg;
        cases.rows.push_back(row);
    }
    b.table(cases);

    // The weak directions of the marginal cases.
    ReportTable weak{QStringLiteral("marginal_cases"),
                     QStringLiteral("Marginal cases: hover lies on these facets of the admissible set; n is the "
                                    "outward unit normal in [T, τx, τy, τz] (N and N m mixed as in eq. 31), a "
                                    "wrench change with a positive component along n cannot be produced."),
                     {QStringLiteral("fault"), QStringLiteral("n_T"), QStringLiteral("n_τx"), QStringLiteral("n_τy"),
                      QStringLiteral("n_τz"), QStringLiteral("weak direction")}};
    for (const HoverAnalysis& h : table.cases) {
        if (h.hoverClass != HoverClass::Marginal) continue;
        for (const WeakDirection& w : h.weakDirections) {
            std::vector<ReportCell> row = {cell(QString::fromStdString(h.fault.name()))};
            for (int k = 0; k < 4; ++k) row.push_back(fixedCell(w.normal[k], 4));
            row.push_back(cell(QString::fromStdString(describeWeakDirection(w))));
            for (ReportCell& c : row) c.background = marginalColour();
            weak.rows.push_back(row);
        }
    }
    if (weak.rows.empty())
        b.para(QStringLiteral("No case is marginal: every reachable hover has a margin above %1.")
                   .arg(settings.marginTolerance * std::max(1.0, hoverWrench(a).norm()), 0, 'g', 2));
    else
        b.table(weak);
    b.content.extraFiles.emplace_back(QStringLiteral("engine_fault_table.json"),
                                      faultTableToJson(a, table, settings).dump(1) + "\n");
    b.content.extraFiles.emplace_back(QStringLiteral("engine_fault_table.csv"), faultTableToCsv(table));
}

// The pre-flight fault audit (docs/fault-audit.md), a part of the fault table's section.
void auditSection(Builder& b, const Airframe& a, const FaultAudit& audit) {
    b.subheading(QStringLiteral("Pre-flight fault audit"));
    b.para(QStringLiteral(
               "What a flight stack's allocator meets after removing the failed rotors, and the settings that fit. A "
               "near-singular allocation (full rank, but a row-normalised condition number above %1) makes a plain "
               "pseudo-inverse allocator amplify demands and geometry errors. CA_FAILURE_MODE is PX4's (1 removes the "
               "first failed motor from the effectiveness matrix); the ArduPilot margin keeps the hover thrust at most "
               "%2 of the remaining rotors' full thrust. The reasons are the cells' details and the second table.")
               .arg(audit.settings.conditionLimit, 0, 'g', 3)
               .arg(audit.settings.hoverThrustLimit, 0, 'g', 3));
    b.table(reportTableOf(faultAuditTable(audit)));
    b.table(reportTableOf(faultAuditReasonsTable(audit)));
    QStringList nearSingular, shortOfThrust;
    for (const FaultAuditCase& c : audit.cases) {
        if (c.allocation.nearSingular) nearSingular << QString::fromStdString(c.fault.name());
        if (!c.ardupilot.thrustMarginOk) shortOfThrust << QString::fromStdString(c.fault.name());
    }
    b.content.summary << QStringLiteral("<b>Fault audit:</b> %1; thrust margin short in %2 of %3 cases.")
                             .arg(nearSingular.isEmpty()
                                      ? QStringLiteral("no near-singular allocation")
                                      : QStringLiteral("near-singular allocation in %1").arg(nearSingular.join(", ")))
                             .arg(shortOfThrust.size())
                             .arg(audit.cases.size());
    b.content.extraFiles.emplace_back(QStringLiteral("engine_fault_audit.json"),
                                      faultAuditToJson(a, audit).dump(1) + "\n");
}

// ---------------------------------------------------------------------------------------------
// 3 Admissible sets

std::vector<FaultCase> chooseSetFaults(const Project& project, const FaultTable& table, const ReportOptions& o) {
    if (!o.setFaults.empty()) {
        std::vector<FaultCase> out(o.setFaults.begin(),
                                   o.setFaults.begin() + std::min<std::size_t>(o.setFaults.size(), kMaxSetFaults));
        return out;
    }
    std::vector<FaultCase> out;
    auto add = [&](const FaultCase& f) {
        if (f.order() == 0 || static_cast<int>(out.size()) >= kMaxSetFaults) return;
        for (const FaultCase& e : out)
            if (e == f) return;
        out.push_back(f);
    };
    const HoverAnalysis* worst = nullptr;
    for (const HoverAnalysis& h : table.cases)
        if (h.fault.order() == 1 && (!worst || h.margin < worst->margin - 1e-9)) worst = &h;  // ties: the first
    if (worst) add(worst->fault);
    if (project.design)
        for (const FaultCase& f : project.design->modes) add(f);
    return out;
}

void setsSection(Builder& b, const Project& project, const FaultTable& table, const ReportOptions& o) {
    b.heading(headings()[2]);
    const Airframe& a = project.airframe;
    const std::vector<FaultCase> faults = chooseSetFaults(project, table, o);
    b.para(QStringLiteral(
               "The control-admissible set Z = A diag(θ) [0, ω_max²]^m (Sec. 3.1) of the healthy airframe and of %1. "
               "Panels (a) and (b) show the yaw-free section τz = 0 of Z in (T, τx, τy) projected onto (τx, T) and "
               "(τy, T); panel (c) the hover section T = m g, τz = 0 in (τx, τy). The cross marks the hover wrench.")
               .arg(faults.empty() ? QStringLiteral("no fault")
                                   : (o.setFaults.empty() ? QStringLiteral("the worst single fault by margin and the "
                                                                           "planner's modes of interest (at most %1)")
                                                                .arg(kMaxSetFaults)
                                                          : QStringLiteral("the chosen faults"))));
    const AdmissibleSet healthy = computeAdmissibleSet(a, a.capacities());
    struct Drawn {
        FaultCase fault;
        AdmissibleSet set;
        HoverAnalysis hover;
    };
    std::vector<Drawn> drawn;
    for (const FaultCase& f : faults)
        drawn.push_back({f, computeAdmissibleSet(a, f.capacity(a.capacities())), analyzeHover(a, f)});

    if (o.setFaults.empty() && !drawn.empty() && drawn.front().fault.order() == 1)
        b.content.summary << QStringLiteral("<b>Worst single fault</b> by hover margin: %1 (%2, margin %3).")
                                 .arg(QString::fromStdString(drawn.front().fault.name()),
                                      classLabel(drawn.front().hover.hoverClass), fx(drawn.front().hover.margin, 4));
    // The table first (it names the figures that follow).
    int fig = b.nextFigureNumber();
    ReportTable sets{
        QStringLiteral("set_faults"),
        QStringLiteral("The cases drawn: class, margin of the hover wrench [N | N m] and size of the set."),
        {QStringLiteral("case"), QStringLiteral("class"), QStringLiteral("margin [N | N m]"), QStringLiteral("facets"),
         QStringLiteral("dimension"), QStringLiteral("figure")}};
    const HoverAnalysis healthyHover = analyzeHover(a, FaultCase{});
    const QColor healthyBg = widgets::style::classBackground(healthyHover.hoverClass);
    sets.rows.push_back({coloured(cell(QStringLiteral("healthy")), healthyBg),
                         coloured(cell(classLabel(healthyHover.hoverClass)), healthyBg),
                         num(healthyHover.margin, fx(healthyHover.margin, 4)),
                         intCell(static_cast<int>(healthy.facets.size())), intCell(healthy.dimension), intCell(fig++)});
    for (const Drawn& d : drawn) {
        const QColor bg = widgets::style::classBackground(d.hover.hoverClass);
        sets.rows.push_back({coloured(cell(QString::fromStdString(d.fault.name())), bg),
                             coloured(cell(classLabel(d.hover.hoverClass)), bg),
                             num(d.hover.margin, fx(d.hover.margin, 4)), intCell(static_cast<int>(d.set.facets.size())),
                             intCell(d.set.dimension), intCell(fig++)});
    }
    b.table(sets);

    b.figure(QStringLiteral("set_healthy"), report::paintAdmissibleSetPanels(a, healthy, nullptr, QString()),
             QStringLiteral("Admissible set of the healthy airframe (%1 facets): (a), (b) yaw-free section τz = 0 "
                            "projected onto the thrust-torque planes, (c) hover section. T in N, τx, τy in N m.")
                 .arg(healthy.facets.size()));
    for (const Drawn& d : drawn) {
        const QString name = QString::fromStdString(d.fault.name());
        b.figure(QStringLiteral("set_%1").arg(name), report::paintAdmissibleSetPanels(a, healthy, &d.set, name),
                 QStringLiteral("Admissible set after fault %1 (%2, margin %3; filled) over the healthy set (dashed): "
                                "(a), (b) yaw-free section τz = 0 projected onto the thrust-torque planes, (c) hover "
                                "section. T in N, τx, τy in N m.")
                     .arg(name, classLabel(d.hover.hoverClass), fx(d.hover.margin, 4)));
    }
}

// ---------------------------------------------------------------------------------------------
// 4 Planner comparison

QString tminText(const std::optional<double>& t) { return t ? fx(*t, 2) : QStringLiteral("none"); }

void plannerSection(Builder& b, const Project& project, const ReportOptions& o) {
    b.heading(headings()[3]);
    if (!project.design) {
        b.content.summary << QStringLiteral("<b>Planner comparison:</b> not run.");
        b.para(o.noDesignNote.isEmpty()
                   ? QStringLiteral("<b>Not run.</b> The project holds no planner comparison (run it in the Planner "
                                    "panel, or let <code>mavrisk report</code> run it).")
                   : o.noDesignNote);
        return;
    }
    const planning::StoredDesign& stored = *project.design;
    const planning::DesignResult& r = stored.result;
    if (!designIsCurrent(project))
        b.html(QStringLiteral("<p class=\"warning\" style=\"color:#b02020\"><b>Stale:</b> the airframe, mission or "
                              "planner settings changed after this comparison was computed (%1); the results below "
                              "describe the earlier inputs.</p>")
                   .arg(esc(stored.createdAt)));
    QString modes;
    for (const planning::ModeInfo& m : r.modes)
        modes += (modes.isEmpty() ? QString() : QStringLiteral(", ")) + esc(m.name);
    const int waypoints = r.rip.plan.waypointCount;
    b.para(r.wrenchModel == planning::WrenchModel::Exact
               ? QStringLiteral("Wrench model: <b>exact</b>. The admissible-set inequalities, violations and readiness "
                                "margins use the rigid body's exact flat wrench T = m |a + g e_z|, τ = J ω̇ + ω × J ω "
                                "(flight-ready plans by sequential convex programming).")
               : QStringLiteral("Wrench model: <b>linearised</b> (the paper's flat map T = m (g + z''), "
                                "τ = J [φ'', θ'', ψ'']); inequalities, violations and readiness margins use it."));
    b.para(QStringLiteral("Design procedure of Sec. 5.3, steps (a)–(f)%1. Fault modes of interest: %2. Mission time "
                          "T_d = %3 s; all planners compared at T = %4 s. e_R (eq. 49) and e_ψ (eq. 50) sum over the "
                          "%5 waypoints; /N divides by their number.%6")
               .arg(stored.createdAt.empty() ? QString() : QStringLiteral(", computed %1").arg(esc(stored.createdAt)))
               .arg(modes.isEmpty() ? QStringLiteral("none") : modes)
               .arg(fx(r.missionTime_s, 2))
               .arg(fx(r.comparisonTime_s, 2))
               .arg(waypoints)
               .arg(o.designNote.isEmpty() ? QString() : QStringLiteral(" ") + o.designNote));

    {
        QStringList times;
        for (const planning::PlannerRun* p : planning::searchedRuns(r))
            if (p->name == "RIP" || p->name == "RSP" || (r.rcpIntersection && p->name == r.rcpIntersection->name))
                times << QStringLiteral("%1 %2 s").arg(esc(p->name), tminText(p->tMin_s));
        QStringList unready;
        if (const planning::PlannerRun* rip = planning::findComparisonRun(r, "RIP"))
            for (std::size_t m = 0; m < r.modes.size() && m < rip->violations.size(); ++m)
                if (rip->violations[m].pairs > 0) unready << esc(r.modes[m].name);
        b.content.summary << QStringLiteral(
                                 "<b>Planners</b> (minimum times): %1; compared at T = %2 s, where RIP "
                                 "violates the fault inequalities of %3 of %4 modes%5; RSP* %6.%7")
                                 .arg(times.join(QStringLiteral(", ")))
                                 .arg(fx(r.comparisonTime_s, 2))
                                 .arg(unready.size())
                                 .arg(r.modes.size())
                                 .arg(unready.isEmpty() ? QString() : QStringLiteral(" (%1)").arg(unready.join(", ")))
                                 .arg(r.rspStarClean ? QStringLiteral("violates none of the selected modes")
                                                     : QStringLiteral("still violates some"))
                                 .arg(designIsCurrent(project) ? QString() : QStringLiteral(" <b>Stale.</b>"));
    }
    planning::DesignTableOptions to;
    if (project.planner) {
        to.violationTolerance = project.planner->settings.violationTolerance;
        to.timeTolerance_s = project.planner->settings.timeSearch.tolerance_s;
    }
    for (const Table& t :
         {planning::minimumTimesTable(r, to), planning::comparisonTable(r, to), planning::readinessTable(r, to)})
        b.table(reportTableOf(t));
    // RSP against RSP*: the paper's one selection round against the iteration to a clean plan.
    const Table rsp = planning::rspComparisonTable(r, to);
    if (!rsp.rows.empty()) {
        b.table(reportTableOf(rsp));
        const Table rounds = planning::rspStarRoundsTable(r);
        if (rounds.rows.empty())
            b.para(esc(rounds.caption));
        else
            b.table(reportTableOf(rounds));
    }
    b.table(reportTableOf(planning::designStepsTable(r)));

    planning::ReportOptions ro;
    json j = planning::designResultToJson(r, ro);
    j["project"] = project.name;
    j["created_at"] = stored.createdAt;
    j["current"] = designIsCurrent(project);
    b.content.extraFiles.emplace_back(QStringLiteral("engine_design.json"), j.dump(1) + "\n");
    b.content.extraFiles.emplace_back(QStringLiteral("engine_design_samples.csv"), planning::designResultToCsv(r, ro));
}

// ---------------------------------------------------------------------------------------------
// 5 Paths and readiness

// Not much wider than it is printed (90 % of the text width, about 590 px at 96 dpi): at 1000 px the
// VTK texts, drawn at fixed pixel sizes, printed at about 5 pt.
const QSize kPathPictureSize(720, 520);
const QSize kSimulationPictureSize(1100, 800);

// The 3D view of the studio's path dock: the simulated plan (or RIP) coloured by its margin to the
// fault flown (or RIP's worst fault), the vehicle at that fault's moment.
struct PathPictureChoice {
    widgets::PathPictureOptions picture;
    QString what;
};
PathPictureChoice choosePathPicture(const Project& project, const studio::SimulationRun* simulation) {
    PathPictureChoice c;
    c.picture.simulation = simulation;
    c.picture.colourByMargin = true;
    if (!project.design) return c;
    const planning::StoredDesign& stored = *project.design;
    if (simulation && !simulation->faults.empty()) {
        c.picture.planner = simulation->planner;
        for (const sim::FaultEvent& e : simulation->faults) c.picture.fault.faults.push_back({e.rotor, e.capacity});
        c.picture.time = simulation->faults.front().time_s;
        c.what = QStringLiteral("the simulated %1 plan and its flight").arg(esc(simulation->planner));
    } else if (const planning::PlannerRun* rip = planning::findComparisonRun(stored.result, "RIP")) {
        if (const std::optional<WorstFault> worst = worstFault(stored, *rip)) {
            c.picture.planner = QStringLiteral("RIP");
            c.picture.fault = worst->fault.fault;
            c.picture.time = worst->fault.time_s;
        }
        c.what = QStringLiteral("the RIP plan");
    }
    return c;
}

void pathsSection(Builder& b, const Project& project, const studio::SimulationRun* simulation, const ReportOptions& o) {
    b.heading(headings()[4]);
    if (!project.design) {
        b.para(
            QStringLiteral("<b>Not run.</b> Paths and readiness maps come from the planner comparison (Section 4)."));
        return;
    }
    const planning::StoredDesign& stored = *project.design;
    const planning::DesignResult& r = stored.result;
    const planning::Mission mission = projectMission(project).mission;
    b.para(QStringLiteral("Planned paths of every planner at T = %1 s and the fault-readiness maps: the signed margin "
                          "of the planned wrench to each fault's admissible set along the plan (> 0 inside; "
                          "negative: that fault at that moment leaves the vehicle unable to follow the plan).")
               .arg(fx(r.comparisonTime_s, 2)));
    if (o.pathPicture || (o.glFigures && widgets::VtkView::platformSupportsGl())) {
        const PathPictureChoice choice = choosePathPicture(project, simulation);
        const widgets::PathPictureOptions& picture = choice.picture;
        const QString& what = choice.what;
        const QString faultName = QString::fromStdString(picture.fault.name());
        b.figure(QStringLiteral("paths_3d"),
                 o.pathPicture ? *o.pathPicture : widgets::renderPathPicture(project, picture, kPathPictureSize),
                 QStringLiteral("3D view of the waypoints and every planner's path at T = %1 s (axes in m); %2 "
                                "coloured by the margin to fault %3's admissible set (red where that fault would "
                                "be fatal), the vehicle drawn at t = %4 s with its failed rotors.")
                     .arg(fx(r.comparisonTime_s, 2), what, faultName, fx(picture.time.value_or(0), 2)),
                 90);
    } else {
        b.note(
            QStringLiteral("The 3D path picture needs an X display (VTK); this report was made without one. Run "
                           "the command under <code>xvfb-run -a</code> for it."));
    }
    b.figure(QStringLiteral("paths"), report::paintPlannedPaths(r, mission),
             QStringLiteral("Planned paths at T = %1 s: (a) top view x, y [m] with the waypoints (black dots), "
                            "(b) altitude z [m] over time t [s].")
                 .arg(fx(r.comparisonTime_s, 2)));
    if (!r.atComparison.empty() && !r.modes.empty()) {
        const int runs = static_cast<int>(r.atComparison.size()), modes = static_cast<int>(r.modes.size());
        const int stackedHeight = runs * (64 + 14 * modes) + 90;
        const QString legend = QStringLiteral(
            "time t [s] along x, fault mode along y, colour the signed margin [N | N m] of the planned wrench to "
            "that mode's admissible set (red: outside, that fault at that moment would be fatal; blue: inside)");
        if (stackedHeight <= 1200) {
            b.figure(QStringLiteral("readiness"),
                     widgets::renderReadinessMap(stored, std::string(), QSize(1000, std::max(300, stackedHeight))),
                     QStringLiteral("Fault-readiness maps of every planner at T = %1 s (the Readiness dock's "
                                    "drawing): %2.")
                         .arg(fx(r.comparisonTime_s, 2), legend));
        } else {
            // Too many to stack readably: the paper's story (RIP, RCP over all modes, RSP, RSP*), a few maps
            // per figure; Table 9 has every planner's smallest margin.
            int readinessTable = 0;
            for (const ReportTable& t : b.content.tables)
                if (t.id == QLatin1String("planner_readiness")) readinessTable = t.number;
            std::vector<std::string> story;
            for (const planning::PlannerRun& run : r.atComparison)
                if (run.name == "RIP" || run.name == "RSP" || run.name == "RSP*" ||
                    (r.rcpIntersection && run.name == r.rcpIntersection->name))
                    story.push_back(run.name);
            const int each = std::clamp(90 + 16 * modes, 200, 1150);
            const int perFigure = std::max(1, 1200 / each);
            for (std::size_t k = 0; k < story.size(); k += perFigure) {
                const std::size_t end = std::min(story.size(), k + perFigure);
                QImage image(1000, each * static_cast<int>(end - k), QImage::Format_ARGB32_Premultiplied);
                image.fill(Qt::white);
                QStringList names;
                {
                    QPainter painter(&image);
                    for (std::size_t i = k; i < end; ++i) {
                        painter.drawImage(QPoint(0, each * static_cast<int>(i - k)),
                                          widgets::renderReadinessMap(stored, story[i], QSize(1000, each)));
                        names << (story[i].find('+') != std::string::npos ? QStringLiteral("RCP over all modes")
                                                                          : QString::fromStdString(story[i]));
                    }
                }
                b.figure(QStringLiteral("readiness_%1").arg(k / perFigure + 1), image,
                         QStringLiteral("Fault-readiness maps of %1 at T = %2 s (the Readiness dock's drawing; the "
                                        "other planners' smallest margins are in Table %3): %4.")
                             .arg(names.join(QStringLiteral(", ")), fx(r.comparisonTime_s, 2))
                             .arg(readinessTable)
                             .arg(legend));
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// 6 Simulation

void simulationSection(Builder& b, const Project& project, const studio::SimulationRun* run, const ReportOptions& o) {
    b.heading(headings()[5]);
    if (!run) {
        b.content.summary << QStringLiteral("<b>Simulation:</b> not run.");
        b.para(
            QStringLiteral("<b>Not run.</b> No closed-loop simulation is part of this report (the studio's "
                           "Simulation panel, or <code>mavrisk report --simulate PLANNER</code>)."));
        return;
    }
    const sim::SimulationResult& res = run->result;
    const sim::SimulationSettings& s = res.settings;
    b.para(QStringLiteral("Closed-loop flight of the %1 plan with the nonlinear 6-DOF model, PD tracking, control "
                          "allocation and RLS capacity estimation (Sec. 2.4, 4). %2")
               .arg(esc(run->planner))
               .arg(res.crashed
                        ? QStringLiteral("<b style=\"color:#b02020\">Crashed:</b> %1.").arg(esc(res.crashMessage))
                        : QStringLiteral("Completed without a crash.")));
    {
        QStringList events;
        for (const sim::FaultEvent& f : s.faults)
            events << (f.kind == sim::FaultKind::Stopped
                           ? QStringLiteral("rotor %1 stopped at t = %2 s").arg(f.rotor + 1).arg(fx(f.time_s, 2))
                           : QStringLiteral("rotor %1 → %2 at t = %3 s")
                                 .arg(f.rotor + 1)
                                 .arg(f.capacity)
                                 .arg(fx(f.time_s, 2)));
        b.content.summary << QStringLiteral("<b>Simulation</b> of the %1 plan (%2): %3, e_R = %4 m.")
                                 .arg(esc(run->planner))
                                 .arg(events.isEmpty() ? QStringLiteral("no fault") : events.join(QStringLiteral(", ")))
                                 .arg(res.crashed ? QStringLiteral("<b>crashed</b> at t = %1 s (%2)")
                                                        .arg(fx(res.crashTime_s, 2), esc(res.crashMessage))
                                                  : QStringLiteral("completed without a crash"))
                                 .arg(g(res.metrics.eR_m));
    }
    ReportTable settings{QStringLiteral("simulation_settings"),
                         QStringLiteral("Simulation settings as used."),
                         {QStringLiteral("setting"), QStringLiteral("value"), QStringLiteral("unit")}};
    auto srow = [&](const QString& n, const ReportCell& v, const QString& u) {
        settings.rows.push_back({cell(n), v, cell(u)});
    };
    srow(QStringLiteral("planner"), cell(run->planner), QStringLiteral("–"));
    srow(QStringLiteral("airframe"), cell(QString::fromStdString(project.airframe.name)), QStringLiteral("–"));
    srow(QStringLiteral("duration"), num(s.duration_s), QStringLiteral("s"));
    srow(QStringLiteral("step (RK4, control period)"), num(s.step_s), QStringLiteral("s"));
    srow(QStringLiteral("motor time constant"), num(s.motorTimeConstant_s), QStringLiteral("s"));
    srow(QStringLiteral("reaction torque of rotor acceleration"),
         cell(s.plant.rotorAccelerationTorque ? "on" : "off (the paper's model)"), QStringLiteral("–"));
    srow(QStringLiteral("allocation"), cell(QString::fromStdString(res.allocation)), QStringLiteral("–"));
    srow(QStringLiteral("fault detection"), cell(QString::fromStdString(sim::detectionSpec(s.detection))),
         QStringLiteral("–"));
    if (s.detection.mode == sim::DetectionMode::Rls) {
        srow(QStringLiteral("detection threshold (estimated capacity)"), num(s.detection.threshold, 3),
             QStringLiteral("–"));
        srow(QStringLiteral("detection hold"), num(s.detection.hold_s, 3), QStringLiteral("s"));
    }
    srow(QStringLiteral("attitude reference"),
         cell(QString::fromLatin1(sim::attitudeReferenceName(s.attitudeReference))), QStringLiteral("–"));
    if (s.attitudeReference == sim::AttitudeReference::Exact)
        srow(QStringLiteral("attitude error"), cell(QString::fromLatin1(sim::attitudeErrorLawName(s.attitudeError))),
             QStringLiteral("–"));
    srow(QStringLiteral("estimation (RLS)"), cell(s.estimation.enabled ? "on" : "off (fault-ignorant)"),
         QStringLiteral("–"));
    srow(QStringLiteral("RLS memory"), num(s.estimation.memory_s), QStringLiteral("s"));
    srow(QStringLiteral("RLS regressor speeds"),
         cell(QString::fromLatin1(sim::regressorSpeedsName(s.estimation.regressorSpeeds))), QStringLiteral("–"));
    srow(QStringLiteral("tilt limit (crash)"), num(s.limits.maxTilt_rad * 180 / 3.14159265358979, 3),
         QStringLiteral("deg"));
    srow(QStringLiteral("sensor noise"), cell(s.noise.any() ? "on" : "off"), QStringLiteral("–"));
    b.table(settings);

    ReportTable faults{QStringLiteral("simulation_faults"),
                       QStringLiteral("Fault events of the flight."),
                       {QStringLiteral("rotor"), QStringLiteral("time [s]"), QStringLiteral("capacity after [–]")}};
    for (const sim::FaultEvent& f : s.faults)
        faults.rows.push_back(
            {intCell(f.rotor + 1), num(f.time_s, fx(f.time_s, 3)),
             f.kind == sim::FaultKind::Stopped ? num(0.0, QStringLiteral("stopped (0)")) : num(f.capacity, 3)});
    if (s.faults.empty()) faults.rows.push_back({cell(QStringLiteral("none")), cell(QString()), cell(QString())});
    b.table(faults);

    const sim::SimulationMetrics& m = res.metrics;
    ReportTable metrics{QStringLiteral("simulation_metrics"),
                        QStringLiteral("Metrics of the flight."),
                        {QStringLiteral("metric"), QStringLiteral("value"), QStringLiteral("unit")}};
    auto mrow = [&](const QString& n, const ReportCell& v, const QString& u) {
        metrics.rows.push_back({cell(n), v, cell(u)});
    };
    mrow(QStringLiteral("simulated time"), num(m.simulatedTime_s, fx(m.simulatedTime_s, 3)), QStringLiteral("s"));
    mrow(QStringLiteral("steps"), intCell(m.steps), QStringLiteral("–"));
    mrow(QStringLiteral("RMS position error"), num(m.rmsPositionError_m), QStringLiteral("m"));
    mrow(QStringLiteral("max position error"), num(m.maxPositionError_m), QStringLiteral("m"));
    mrow(QStringLiteral("e_R (eq. 49) over %1 waypoints").arg(m.errorSamples), num(m.eR_m), QStringLiteral("m"));
    mrow(QStringLiteral("e_ψ (eq. 50)"), num(m.ePsi_rad), QStringLiteral("rad"));
    mrow(QStringLiteral("max tilt"), num(m.maxTilt_rad * 180 / 3.14159265358979, 3), QStringLiteral("deg"));
    mrow(QStringLiteral("steps with a rotor at a limit"), num(100 * m.saturatedFraction, 3), QStringLiteral("%"));
    for (const sim::FaultSettling& f : m.settling)
        mrow(QStringLiteral("θ̂ of the changed rotors within %1 % after t = %2 s")
                 .arg(100 * m.settlingTolerance)
                 .arg(fx(f.eventTime_s, 2)),
             f.faultedSettled ? num(f.faultedSettlingTime_s, fx(f.faultedSettlingTime_s, 3))
                              : cell(QStringLiteral("never")),
             QStringLiteral("s"));
    for (const sim::Detection& d : res.detections)
        mrow(QStringLiteral("M%1 declared failed%2%3")
                 .arg(d.rotor + 1)
                 .arg(d.falseAlarm ? QStringLiteral(" (false alarm)") : QString())
                 .arg(std::isnan(d.withdrawnTime_s)
                          ? QString()
                          : QStringLiteral(", withdrawn at %1 s").arg(fx(d.withdrawnTime_s, 3))),
             num(d.time_s, fx(d.time_s, 3)), QStringLiteral("s"));
    mrow(QStringLiteral("crashed"),
         cell(res.crashed ? QString::fromLatin1(sim::crashReasonName(res.crashReason)) : QStringLiteral("no")),
         QStringLiteral("–"));
    if (res.crashed)
        mrow(QStringLiteral("crash time"), num(res.crashTime_s, fx(res.crashTime_s, 3)), QStringLiteral("s"));
    b.table(metrics);

    if (!res.samples.empty())
        b.figure(
            QStringLiteral("simulation"),
            o.simulationPicture ? *o.simulationPicture : widgets::renderSimulationPlots(*run, kSimulationPictureSize),
            QStringLiteral("Simulated flight of the %1 plan (the Simulation panel's plots): reference and flown "
                           "position x, y, z [m] over t [s], tracking error |e| [m], rotor speeds [rad/s] with "
                           "the limit ω_max, true capacity θ (dashed) and the capacity θ̂ the allocation was given [–]; "
                           "fault events, detections and a crash are marked.")
                .arg(esc(run->planner)));
}

// ---------------------------------------------------------------------------------------------
// 7 Fault campaign

const QSize kWindPictureSize(1100, 600);

void campaignSection(Builder& b, const Project& project, const ReportOptions& o) {
    b.heading(headings()[6]);
    if (!project.campaign) {
        b.content.summary << QStringLiteral("<b>Fault campaign:</b> no campaign stored.");
        b.para(QStringLiteral(
            "<b>No campaign stored.</b> A fault campaign flies every plan with faults injected at many moments "
            "(the studio's Campaign dock, or <code>mavrisk campaign</code>); the project stores the last one."));
        return;
    }
    const campaign::StoredCampaign& stored = *project.campaign;
    const campaign::CampaignResult& r = stored.result;
    const campaign::CampaignSettings& s = r.settings;
    const bool current = campaign::campaignIsCurrent(project);
    QStringList planners;
    for (const campaign::PlanSummary& p : r.plans) planners << esc(p.planner);
    // What the flights estimated, from the stored inputs (the simulation settings as flown).
    const nlohmann::json flown = stored.inputs.value("simulation", nlohmann::json::object());
    const bool rls = flown.value("estimation", nlohmann::json::object()).value("enabled", false);
    const sim::DetectionMode detection = r.simulation.detection.mode;
    const QString allocation = QString::fromUtf8(sim::allocationMethodName(r.simulation.allocation));
    QString estimation;
    if (detection == sim::DetectionMode::Ideal)
        estimation = QStringLiteral("ideal detection (the controller is told the true capacities at the fault time)");
    else if (detection == sim::DetectionMode::Delay)
        estimation = QStringLiteral("detection %1 s after the fault (the controller is then told the true capacities)")
                         .arg(r.simulation.detection.delay_s);
    else if (!rls)
        estimation = QStringLiteral("no estimation (fault-ignorant)");
    else if (detection == sim::DetectionMode::Rls)
        estimation = QStringLiteral(
                         "RLS capacity estimation with fault detection (a rotor estimated below %1 for "
                         "%2 s is declared failed)")
                         .arg(r.simulation.detection.threshold)
                         .arg(r.simulation.detection.hold_s);
    else
        estimation = QStringLiteral("RLS capacity estimation (the raw estimate allocated)");
    estimation += QStringLiteral(", %1 allocation").arg(allocation);
    b.para(QStringLiteral("Closed-loop flights of the plans %1 with rotor faults injected: %2 modes (%3) x %4, "
                          "%5 flights in all; seed %6; %7. A flight <i>survived</i> when it did not crash and its "
                          "position error after the fault stayed within %8 m, <i>degraded</i> above that, "
                          "<i>crashed</i> when the simulation stopped it.%9")
               .arg(planners.join(QStringLiteral(", ")))
               .arg(r.modes.size())
               .arg(esc(QString::fromStdString(faultListText(s.modes))))
               .arg(s.sampling == campaign::Sampling::Grid
                        ? QStringLiteral("K = %1 fault times t_j = (j + 1/2) T / K over each plan").arg(s.times)
                        : QStringLiteral("Monte Carlo, N = %1 draws per plan (modes by the rotor failure "
                                         "probabilities, times uniform over the plan)")
                              .arg(s.samples))
               .arg(r.totalFlights)
               .arg(s.seed)
               .arg(estimation)
               .arg(g(s.degradedThreshold_m))
               .arg(current ? QString()
                            : QStringLiteral(" <b style=\"color:#b02020\">Stale:</b> the airframe, mission, planner, "
                                             "simulation block or stored design changed since it was flown.")));

    ReportTable survival{
        QStringLiteral("campaign_survival"),
        QStringLiteral("Survival per plan and fault mode, with the Wilson 95 % interval."),
        {QStringLiteral("plan"), QStringLiteral("mode"), QStringLiteral("flights"), QStringLiteral("survived"),
         QStringLiteral("degraded"), QStringLiteral("crashed"), QStringLiteral("survival [%]"),
         QStringLiteral("95 % low [%]"), QStringLiteral("95 % high [%]")}};
    const auto srow = [&](const QString& plan, const QString& mode, const campaign::OutcomeCounts& c) {
        survival.rows.push_back({cell(plan), cell(mode), intCell(c.flights), intCell(c.survived), intCell(c.degraded),
                                 intCell(c.crashed),
                                 coloured(num(100 * c.survival.fraction, fx(100 * c.survival.fraction, 1)),
                                          c.survived == c.flights ? goodColour()
                                          : c.survived == 0       ? badColour()
                                                                  : warnColour()),
                                 num(100 * c.survival.low, fx(100 * c.survival.low, 1)),
                                 num(100 * c.survival.high, fx(100 * c.survival.high, 1))});
    };
    for (const campaign::PlanSummary& p : r.plans) {
        srow(QString::fromStdString(p.planner), QStringLiteral("all"), p.overall);
        for (std::size_t m = 0; m < p.perMode.size(); ++m)
            srow(QString::fromStdString(p.planner), QString::fromStdString(r.modes[m]), p.perMode[m]);
        b.content.summary << QStringLiteral(
                                 "<b>Fault campaign, %1:</b> survived %2 of %3 flights (%4 %, 95 % "
                                 "interval %5-%6 %).")
                                 .arg(esc(p.planner))
                                 .arg(p.overall.survived)
                                 .arg(p.overall.flights)
                                 .arg(fx(100 * p.overall.survival.fraction, 0), fx(100 * p.overall.survival.low, 0),
                                      fx(100 * p.overall.survival.high, 0));
    }
    b.table(survival);

    ReportTable confusion{QStringLiteral("campaign_confusion"),
                          QStringLiteral("The readiness prediction (margin >= 0 at the fault time: predicted "
                                         "survivable) against the flights (survived or not)."),
                          {QStringLiteral("plan"), QStringLiteral("TP: margin >= 0, survived"),
                           QStringLiteral("FP: margin >= 0, not survived"), QStringLiteral("FN: margin < 0, survived"),
                           QStringLiteral("TN: margin < 0, not survived")}};
    for (const campaign::PlanSummary& p : r.plans)
        confusion.rows.push_back({cell(QString::fromStdString(p.planner)), intCell(p.confusion.truePositive),
                                  intCell(p.confusion.falsePositive), intCell(p.confusion.falseNegative),
                                  intCell(p.confusion.trueNegative)});
    b.table(confusion);

    if (!r.winds.empty()) {  // a wind sweep: the per-wind table and survival against wind speed
        ReportTable wind{
            QStringLiteral("campaign_wind"),
            QStringLiteral("Survival per plan and wind condition (speed [m/s], or a Monte Carlo speed "
                           "bin, and turbulence; directions pooled), with the Wilson 95 % interval."),
            {QStringLiteral("plan"), QStringLiteral("wind speed low [m/s]"), QStringLiteral("wind speed high [m/s]"),
             QStringLiteral("turbulence"), QStringLiteral("flights"), QStringLiteral("survived"),
             QStringLiteral("degraded"), QStringLiteral("crashed"), QStringLiteral("survival [%]"),
             QStringLiteral("95 % low [%]"), QStringLiteral("95 % high [%]")}};
        for (const campaign::PlanSummary& p : r.plans)
            for (std::size_t w = 0; w < p.perWind.size(); ++w) {
                const campaign::OutcomeCounts& c = p.perWind[w];
                wind.rows.push_back({cell(QString::fromStdString(p.planner)),
                                     num(r.winds[w].speedLow_mps, g(r.winds[w].speedLow_mps)),
                                     num(r.winds[w].speedHigh_mps, g(r.winds[w].speedHigh_mps)),
                                     cell(QString::fromLatin1(campaign::turbulenceLevelName(r.winds[w].turbulence))),
                                     intCell(c.flights), intCell(c.survived), intCell(c.degraded), intCell(c.crashed),
                                     num(100 * c.survival.fraction, fx(100 * c.survival.fraction, 1)),
                                     num(100 * c.survival.low, fx(100 * c.survival.low, 1)),
                                     num(100 * c.survival.high, fx(100 * c.survival.high, 1))});
            }
        b.table(wind);
        b.figure(QStringLiteral("campaign_wind"),
                 o.windPicture ? *o.windPicture : widgets::renderWindSurvivalChart(r, kWindPictureSize),
                 QStringLiteral("Survival [%] against wind speed [m/s] per plan (and turbulence level), each point "
                                "the flights of one wind condition, directions pooled; the band is the Wilson 95 % "
                                "interval."));
    }

    const widgets::CampaignMapData data = widgets::campaignMapData(project);
    for (std::size_t plan = 0; plan < r.plans.size(); ++plan)
        b.figure(QStringLiteral("campaign_%1").arg(plan + 1),
                 widgets::renderCampaignPlan(data, static_cast<int>(plan), 1400, 17),
                 QStringLiteral("Fault campaign of the %1 plan. Left: every flight, at its fault time t [s] (x) and "
                                "fault mode (y), coloured survived (green), degraded (amber: position error after the "
                                "fault above %2 m) or crashed (dark red). Right: the readiness margin of the same plan "
                                "over the same axes, the signed distance [N, N m] of the planned wrench to the mode's "
                                "admissible set (red: the fault would be fatal there; blue: margin kept).")
                     .arg(esc(r.plans[plan].planner))
                     .arg(g(s.degradedThreshold_m)));
}

// ---------------------------------------------------------------------------------------------
// 8 Contingency

void contingencySection(Builder& b, const Project& project, const ReportOptions& o) {
    b.heading(headings()[7]);
    if (!project.contingency) {
        b.content.summary << QStringLiteral("<b>Contingency:</b> no tree stored.");
        b.para(QStringLiteral(
            "<b>No contingency tree stored.</b> A contingency tree plans, for every fault mode at every fault time "
            "of a plan, a recovery branch (continue to the mission's end, else stop and hold, else none): the "
            "studio's Contingency dock, or <code>mavrisk contingency --save-results</code>."));
    } else {
        const StoredContingency& stored = *project.contingency;
        const bool current = contingencyIsCurrent(project);
        b.para(QStringLiteral("Recovery branches planned before take-off from each plan's state at the detection "
                              "time (fault time + the detector's expected delay), on the detected mode's admissible "
                              "set with the exact flat wrench. A plan is <i>contingency-ready</i> when every cell "
                              "has a branch.%1")
                   .arg(current ? QString()
                                : QStringLiteral(" <b style=\"color:#b02020\">Stale:</b> the design or its inputs "
                                                 "changed since the trees were planned; tree-mode flights do not "
                                                 "use them.")));
        ReportTable completeness{
            QStringLiteral("contingency_completeness"),
            QStringLiteral("Tree completeness per plan: the cells (modes x fault times) and the kind of branch "
                           "each has."),
            {QStringLiteral("plan"), QStringLiteral("T [s]"), QStringLiteral("step [s]"), QStringLiteral("detection"),
             QStringLiteral("delay [s]"), QStringLiteral("modes"), QStringLiteral("cells"), QStringLiteral("continue"),
             QStringLiteral("stop"), QStringLiteral("none"), QStringLiteral("contingency_ready")}};
        for (const planning::ContingencyTree& t : stored.trees) {
            const bool ready = t.ready();
            completeness.rows.push_back(
                {cell(QString::fromStdString(t.planner)), num(t.planDuration_s, fx(t.planDuration_s, 2)),
                 num(t.settings.step_s, g(t.settings.step_s)), cell(QString::fromStdString(t.settings.detection)),
                 num(t.settings.detectionDelay_s, g(t.settings.detectionDelay_s)),
                 intCell(static_cast<int>(t.modes.size())), intCell(static_cast<int>(t.cells.size())),
                 intCell(t.count(planning::BranchKind::Continue)), intCell(t.count(planning::BranchKind::Stop)),
                 coloured(intCell(t.count(planning::BranchKind::None)), ready ? goodColour() : badColour()),
                 coloured(cell(ready ? QStringLiteral("yes") : QStringLiteral("no")),
                          ready ? goodColour() : badColour())});
            b.content.summary << QStringLiteral(
                                     "<b>Contingency, %1:</b> %2 of %3 cells have a branch (continue %4, stop %5); "
                                     "%6.")
                                     .arg(esc(t.planner))
                                     .arg(t.count(planning::BranchKind::Continue) + t.count(planning::BranchKind::Stop))
                                     .arg(t.cells.size())
                                     .arg(t.count(planning::BranchKind::Continue))
                                     .arg(t.count(planning::BranchKind::Stop))
                                     .arg(ready ? QStringLiteral("contingency-ready")
                                                : QStringLiteral("not contingency-ready"));
        }
        b.table(completeness);
        for (std::size_t i = 0; i < stored.trees.size(); ++i) {
            const planning::ContingencyTree& t = stored.trees[i];
            const int height = 260 + 34 * static_cast<int>(t.modes.size());
            b.figure(QStringLiteral("contingency_%1").arg(i + 1),
                     widgets::renderContingencyMap(t, QSize(1400, std::min(1400, height))),
                     QStringLiteral("Contingency map of the %1 plan: fault time t [s] (x, one cell every %2 s) and "
                                    "fault mode (y), each cell coloured by the branch planned from t + %3 s: continue "
                                    "to the mission's end (green), stop and hold (amber) or none (red: no way out).")
                         .arg(esc(t.planner))
                         .arg(g(t.settings.step_s))
                         .arg(g(t.settings.detectionDelay_s)));
        }
    }

    // Survival with and without contingency: one row per plan of each campaign held.
    std::vector<const campaign::StoredCampaign*> campaigns;
    if (project.campaign) campaigns.push_back(project.campaign.get());
    for (const auto& c : o.comparedCampaigns)
        if (c) campaigns.push_back(c.get());
    if (campaigns.empty()) {
        b.note(
            QStringLiteral("No fault campaign stored: survival with and without contingency is compared when "
                           "campaigns flown both ways are given."));
        return;
    }
    ReportTable survival{
        QStringLiteral("contingency_campaigns"),
        QStringLiteral("Fault-campaign survival with and without contingency: survival counts survived + stopped "
                       "(a stop branch's hold reached and held), with the Wilson 95 % interval."),
        {QStringLiteral("plan"), QStringLiteral("contingency"), QStringLiteral("detection"), QStringLiteral("flights"),
         QStringLiteral("survived"), QStringLiteral("stopped"), QStringLiteral("degraded"), QStringLiteral("crashed"),
         QStringLiteral("survival [%]"), QStringLiteral("95 % low [%]"), QStringLiteral("95 % high [%]")}};
    bool with = false, without = false;
    for (const campaign::StoredCampaign* c : campaigns) {
        const campaign::CampaignResult& r = c->result;
        const ContingencyMode mode = r.settings.contingency.mode;
        (mode == ContingencyMode::Off ? without : with) = true;
        for (const campaign::PlanSummary& p : r.plans) {
            const campaign::OutcomeCounts& n = p.overall;
            survival.rows.push_back({cell(QString::fromStdString(p.planner)),
                                     cell(QString::fromStdString(contingencyDescription(r.settings.contingency))),
                                     cell(QString::fromStdString(sim::detectionSpec(r.simulation.detection))),
                                     intCell(n.flights), intCell(n.survived), intCell(n.stopped), intCell(n.degraded),
                                     intCell(n.crashed),
                                     num(100 * n.survival.fraction, fx(100 * n.survival.fraction, 1)),
                                     num(100 * n.survival.low, fx(100 * n.survival.low, 1)),
                                     num(100 * n.survival.high, fx(100 * n.survival.high, 1))});
        }
    }
    b.table(survival);
    if (!with || !without)
        b.note(QStringLiteral("The project holds one campaign, flown %1 contingency; the other row comes from a "
                              "campaign flown %2 it (the Campaign dock's Contingency choice, or <code>mavrisk "
                              "campaign --contingency</code>), and a project stores its last campaign only.")
                   .arg(with ? QStringLiteral("with") : QStringLiteral("without"),
                        with ? QStringLiteral("without") : QStringLiteral("with")));
}

// ---------------------------------------------------------------------------------------------
// 9 Paper comparison

// Near, not equal: a file's positions are decimals where the preset's come from cos/sin.
bool matchesPreset(const Airframe& a, const Airframe& p) {
    auto close = [](double x, double y) { return std::abs(x - y) <= 1e-9 * std::max({1.0, std::abs(x), std::abs(y)}); };
    if (a.rotorCount() != p.rotorCount() || !close(a.mass_kg, p.mass_kg) || !close(a.gravity_mps2, p.gravity_mps2))
        return false;
    for (int k = 0; k < 3; ++k)
        if (!close(a.inertia_kgm2[k], p.inertia_kgm2[k])) return false;
    for (int i = 0; i < a.rotorCount(); ++i) {
        const Rotor &x = a.rotors[i], &y = p.rotors[i];
        if (x.spin != y.spin || !close(x.thrustCoefficient, y.thrustCoefficient) ||
            !close(x.dragCoefficient, y.dragCoefficient) || !close(x.omegaMax_radps, y.omegaMax_radps) ||
            !close(x.capacity, y.capacity))
            return false;
        if ((x.position_m - y.position_m).norm() > 1e-9 || (x.axis.normalized() - y.axis.normalized()).norm() > 1e-9)
            return false;
    }
    return true;
}

void paperSection(Builder& b, const Airframe& a) {
    b.heading(headings()[8]);
    const Preset* match = nullptr;
    QStringList ids;
    for (const Preset& p : paperPresets()) {
        ids << QString::fromStdString(p.id);
        if (!match && matchesPreset(a, makeSymmetricAirframe(p.spec))) match = &p;
    }
    if (!match) {
        b.content.summary << QStringLiteral("<b>Paper:</b> not one of the paper's airframes.");
        b.para(QStringLiteral("Not one of the paper's airframes: the airframe differs from each of the five presets "
                              "(%1) in some parameter, so there are no printed tables to compare with.")
                   .arg(ids.join(QStringLiteral(", "))));
        return;
    }
    std::vector<PaperTableCheck> checks;
    json doc;
    try {
        checks = checkEmbeddedPaperTables();
        doc = embeddedPaperTables();
    } catch (const std::exception& e) {
        b.para(QStringLiteral("The airframe is the paper's %1, but its tables could not be read: %2")
                   .arg(esc(match->description), esc(std::string(e.what()))));
        return;
    }
    b.para(QStringLiteral("The airframe is the paper's <b>%1</b>. The paper's printed residuals (its sign, "
                          "A Ω* − u_ref; T in N, torques in N m) against exact computation, cell by cell: a cell "
                          "matches when it agrees within half a unit of the printed last digit. Green: matches, red: "
                          "differs (known reasons below each table, from docs/paper-errata.md).")
               .arg(esc(match->description)));
    int allCells = 0, allMatching = 0;
    for (std::size_t t = 0; t < checks.size(); ++t) {
        const PaperTableCheck& check = checks[t];
        const json& columns = doc["tables"][t]["columns"];
        std::vector<std::size_t> cols;
        for (std::size_t c = 0; c < columns.size(); ++c)
            if (columns[c].value("preset", std::string()) == match->id) cols.push_back(c);
        if (cols.empty()) continue;
        ReportTable tab{QStringLiteral("paper_table_%1").arg(QString::fromStdString(check.id)),
                        QString(),
                        {QStringLiteral("fault")}};
        const char* comp[4] = {"T [N]", "τx [N m]", "τy [N m]", "τz [N m]"};
        for (std::size_t c : cols) {
            const bool yawFree = columns[c].value("problem", std::string()) == "yaw_free";
            const QString prefix =
                cols.size() > 1 ? (yawFree ? QStringLiteral("yaw-free ") : QStringLiteral("full ")) : QString();
            for (int k = 0; k < (yawFree ? 3 : 4); ++k)
                tab.columns << prefix + QString::fromUtf8(comp[k]) + QStringLiteral(" printed → computed");
        }
        tab.columns << QStringLiteral("note");
        int cells = 0, matching = 0;
        for (const PaperRow& row : check.rows) {
            std::vector<ReportCell> out = {
                cell(row.printedFault == row.fault
                         ? QString::fromStdString(row.fault)
                         : QStringLiteral("%1 (printed %2)")
                               .arg(QString::fromStdString(row.fault), QString::fromStdString(row.printedFault)))};
            for (std::size_t c : cols) {
                if (c >= row.columns.size()) continue;
                for (const PaperCell& pc : row.columns[c]) {
                    const double v = std::abs(pc.computed) < 5e-13 ? 0.0 : pc.computed;
                    // Text, not a number: the CSV/JSON cell keeps both the printed and the computed value.
                    ReportCell rc = cell(QStringLiteral("%1 → %2").arg(QString::fromStdString(pc.printed), fx(v, 4)));
                    rc.background = pc.matches ? goodColour() : badColour();
                    out.push_back(rc);
                    ++cells;
                    matching += pc.matches;
                }
            }
            out.push_back(cell(QString::fromStdString(row.note)));
            tab.rows.push_back(out);
        }
        allCells += cells;
        allMatching += matching;
        tab.caption = QStringLiteral("The paper's Table %1 (%2), columns of %3: %4 of %5 cells match, %6 differ.")
                          .arg(QString::fromStdString(check.id), esc(check.title), QString::fromStdString(match->id))
                          .arg(matching)
                          .arg(cells)
                          .arg(cells - matching);
        b.table(tab);
        if (!check.knownDifferences.empty()) {
            QString list = QStringLiteral("<ul>");
            for (const std::string& d : check.knownDifferences) list += QStringLiteral("<li>%1</li>").arg(esc(d));
            b.html(list + QStringLiteral("</ul>"));
        }
    }
    b.content.summary << QStringLiteral(
                             "<b>Paper:</b> the airframe is the paper's %1; %2 of %3 printed cells of its "
                             "tables match (Section 8 lists the differences and their reasons).")
                             .arg(esc(match->description))
                             .arg(allMatching)
                             .arg(allCells);
    b.para(QStringLiteral("In all: <b>%1 of %2</b> printed cells for this airframe match, %3 differ.")
               .arg(allMatching)
               .arg(allCells)
               .arg(allCells - allMatching));
}

// ---------------------------------------------------------------------------------------------
// 8 Data files

void dataSection(Builder& b) {
    b.heading(headings()[9], false);
    QString list = QStringLiteral(
        "<p>Every table of this report is also written as CSV (header row with units) and JSON "
        "({\"id\", \"caption\", \"columns\", \"rows\"}, numbers at full precision) when tables are exported "
        "(<code>mavrisk report --tables DIR</code>; the studio writes them into the folder "
        "&lt;report name&gt;-tables beside the report):</p><table class=\"data\" border=\"1\" cellspacing=\"0\" "
        "cellpadding=\"3\"><thead><tr><th>table</th><th>files</th></tr></thead><tbody>");
    for (const ReportTable& t : b.content.tables)
        list += QStringLiteral("<tr><td>Table %1</td><td><code>%2.csv</code>, <code>%2.json</code></td></tr>")
                    .arg(t.number)
                    .arg(t.id);
    for (const auto& f : b.content.extraFiles)
        list += QStringLiteral("<tr><td>engine export</td><td><code>%1</code></td></tr>").arg(f.first);
    list += QStringLiteral("</tbody></table>");
    b.html(list);
}

}  // namespace

QStringList reportSectionHeadings() { return headings(); }

ReportContent buildProjectReport(const Project& project, const studio::SimulationRun* simulation,
                                 const ReportOptions& options) {
    Builder b;
    const Airframe& a = project.airframe;
    validateAirframe(a);
    b.content.projectName = QString::fromStdString(project.name.empty() ? a.name : project.name);
    b.content.title = QStringLiteral("MAV Risk Studio report: %1").arg(b.content.projectName);
    b.content.date = QDateTime::currentDateTimeUtc().toString(QStringLiteral("yyyy-MM-dd HH:mm 'UTC'"));
    b.content.version = QStringLiteral(MAVRISK_VERSION);

    ProgressSink* progress = options.progress;
    auto step = [progress](double fraction, const char* stage) {
        throwIfCancelled(progress);
        reportProgress(progress, fraction, stage);
    };
    step(0.0, "airframe");
    airframeSection(b, a);
    ControllabilitySettings settings;
    settings.wrench = projectWrenchModel(project);
    SubProgress tableProgress(progress, 0.02, 0.5, "fault table: ");
    const FaultTable table = analyzeFaultTable(a, enumerateFaultCases(a.rotorCount(), std::min(2, a.rotorCount())),
                                               settings, progress ? &tableProgress : nullptr);
    step(0.5, "fault table");
    faultSection(b, a, table, settings);
    FaultAuditSettings auditSettings;
    auditSettings.maxOrder = std::min(2, a.rotorCount());
    SubProgress auditProgress(progress, 0.5, 0.55, "fault audit: ");
    auditSection(b, a, auditFaults(a, auditSettings, progress ? &auditProgress : nullptr));
    step(0.55, "admissible sets");
    setsSection(b, project, table, options);
    step(0.75, "planner comparison");
    plannerSection(b, project, options);
    step(0.8, "paths and readiness");
    pathsSection(b, project, simulation, options);
    step(0.88, "simulation");
    simulationSection(b, project, simulation, options);
    step(0.89, "campaign");
    campaignSection(b, project, options);
    step(0.895, "contingency");
    contingencySection(b, project, options);
    step(0.9, "comparison with the paper");
    paperSection(b, a);
    dataSection(b);
    step(0.92, "writing");
    return b.content;
}

void renderReportPictures(const Project& project, const studio::SimulationRun* simulation, ReportOptions& options) {
    if (project.design && options.glFigures && !options.pathPicture) {
        if (widgets::VtkView::platformSupportsGl())
            options.pathPicture =
                widgets::renderPathPicture(project, choosePathPicture(project, simulation).picture, kPathPictureSize);
        else
            options.glFigures = false;  // the report notes that the picture needs a display
    }
    if (simulation && !simulation->result.samples.empty() && !options.simulationPicture)
        options.simulationPicture = widgets::renderSimulationPlots(*simulation, kSimulationPictureSize);
    if (project.campaign && !project.campaign->result.winds.empty() && !options.windPicture)
        options.windPicture = widgets::renderWindSurvivalChart(project.campaign->result, kWindPictureSize);
}

}  // namespace mavrisk::report
