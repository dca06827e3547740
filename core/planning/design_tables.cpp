#include "core/planning/design_tables.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/planning/design_store.h"
#include "core/planning/plan_report.h"

namespace mavrisk::planning {

namespace {

std::string feasibleText(const Plan& p) { return p.feasible() ? (p.passesWaypoints ? "yes" : "yes*") : "NO"; }

TableCell minimumTimeCell(const std::optional<double>& t) {
    return t ? fixedCell(*t, 2) : textCell("none", CellTone::Bad);
}

double worstReadiness(const PlannerRun& run, std::size_t mode) {
    double worst = std::numeric_limits<double>::infinity();
    for (const auto& row : run.readiness)
        if (mode < row.size()) worst = std::min(worst, row[mode]);
    return worst;
}

// A margin: small ones in significant digits, so a boundary value does not read as 0.0000.
TableCell marginCell(double v, double tolerance) {
    if (!std::isfinite(v)) return textCell("–");
    TableCell c = measuredCell(v, tolerance);
    c.tone = v < -tolerance ? CellTone::Bad : CellTone::Good;
    return c;
}

int violatedPairs(const PlannerRun& run) {
    int n = 0;
    for (const ViolationCount& v : run.violations) n += v.pairs;
    return n;
}
int violatedSamples(const PlannerRun& run) {
    int n = 0;
    for (const ViolationCount& v : run.violations) n += v.samples;
    return n;
}

std::string twoDecimals(double v) { return fixedText(v, 2); }

}  // namespace

Table minimumTimesTable(const DesignResult& r, const DesignTableOptions& o) {
    Table t;
    t.id = "planner_minimum_times";
    t.title = "Minimum times (Tables 8, 10, 12)";
    const std::vector<const PlannerRun*> runs = searchedRuns(r);
    t.caption =
        runs.empty()
            ? "No minimum-time searches: every planner ran at a fixed time."
            : "Each planner at its own minimum mission time T_min (like the paper's Tables 8, 10, 12): the shortest "
              "time with a feasible plan passing every waypoint within the tolerance" +
                  (o.timeTolerance_s ? " (bisection to " + generalText(*o.timeTolerance_s) + " s)" : std::string()) +
                  "; none: no acceptable plan up to the search limit. e_R = eq. (49), e_ψ = eq. (50) over the N = " +
                  std::to_string(r.rip.plan.waypointCount) + " waypoints; /N divides by N.";
    t.columns = {{"planner", ""}, {"T_min", "s"},   {"e_R", "m"},     {"e_R/N", "m"},
                 {"e_ψ", "rad"},  {"e_ψ/N", "rad"}, {"feasible", ""}, {"inequalities per sample", ""}};
    const bool contingency =
        std::any_of(runs.begin(), runs.end(), [](const PlannerRun* p) { return p->contingency.has_value(); });
    if (contingency) {
        t.columns.push_back({"T_min without contingency", "s"});
        t.columns.push_back({"contingency", ""});
        t.columns.push_back({"cost", "s"});
        t.columns.push_back({"trees", ""});
        t.columns.push_back({"contingency search", "s"});
        t.caption +=
            " Contingency-ready: T_min is the shortest time whose contingency tree (every mode of interest x "
            "fault times on the grid) has a branch in every cell; cost = T_min - T_min without; trees planned "
            "and the wall time of that search (RIP and RSP; RCP is not subject to it).";
    }
    for (const PlannerRun* p : runs) {
        if (!plannerSelected(p->name, o.planners)) continue;
        const int n = std::max(1, p->plan.waypointCount);
        std::vector<TableCell> row = {textCell(p->name),
                                      minimumTimeCell(p->tMin_s),
                                      generalCell(p->plan.eR_m),
                                      generalCell(p->plan.eR_m / n),
                                      generalCell(p->plan.ePsi_rad),
                                      generalCell(p->plan.ePsi_rad / n),
                                      textCell(feasibleText(p->plan)),
                                      countCell(p->facetsPerSample)};
        if (contingency) {
            if (const auto& c = p->contingency) {
                const bool ready = c->status == ContingencySearch::Status::Ready;
                row.push_back(minimumTimeCell(c->plainTMin_s));
                row.push_back(textCell(ready ? "ready"
                                             : (c->status == ContingencySearch::Status::NoCompleteTree
                                                    ? "no complete tree up to the search limit"
                                                    : "no plan"),
                                       ready ? CellTone::Plain : CellTone::Bad));
                row.push_back(ready ? fixedCell(c->cost_s(), 2) : textCell("—"));
                row.push_back(countCell(c->trees));
                row.push_back(fixedCell(c->wallTime_s, 1));
            } else {
                for (int k = 0; k < 5; ++k) row.push_back(textCell("—"));
            }
        }
        t.rows.push_back(std::move(row));
    }
    return t;
}

Table comparisonTable(const DesignResult& r, const DesignTableOptions& o) {
    Table t;
    t.id = "planner_violations";
    t.title = "At comparison time (Tables 9, 11, 13)";
    const std::size_t samples = r.atComparison.empty() ? 0 : r.atComparison.front().plan.samples.size();
    t.caption = "All planners at the comparison time T = " + twoDecimals(r.comparisonTime_s) +
                " s (like the paper's Tables 9, 11, 13). Violated fault inequalities per mode as "
                "(sample, inequality) pairs / distinct samples: a pair is one of the " +
                std::to_string(samples) +
                " constraint samples of the plan and one of the distinct facets of that mode's admissible set "
                "(eq. 43) with n·u − e > " +
                generalText(o.violationTolerance, 3) +
                " (N or N m), u = the planned wrench [T, τx, τy, τz]. yes*: feasible but outside the waypoint "
                "tolerance; NO: infeasible.";
    t.columns = {{"planner", ""}, {"feasible", ""}, {"e_R", "m"}, {"e_ψ", "rad"}};
    for (const ModeInfo& m : r.modes) t.columns.push_back({m.name, ""});
    for (const PlannerRun& run : r.atComparison) {
        if (!plannerSelected(run.name, o.planners)) continue;
        std::vector<TableCell> row = {textCell(run.name), textCell(feasibleText(run.plan)), generalCell(run.plan.eR_m),
                                      generalCell(run.plan.ePsi_rad)};
        for (std::size_t m = 0; m < r.modes.size(); ++m) {
            if (m >= run.violations.size()) {
                row.push_back(textCell("–"));
                continue;
            }
            const ViolationCount& v = run.violations[m];
            TableCell c = numberCell(v.pairs, std::to_string(v.pairs) + "/" + std::to_string(v.samples),
                                     v.pairs ? CellTone::Bad : CellTone::Good);
            c.detail = std::to_string(v.pairs) + " (sample, inequality) pairs at " + std::to_string(v.samples) +
                       " distinct samples; " + std::to_string(v.facets.size()) + " distinct inequalities of " +
                       r.modes[m].name + "'s " + std::to_string(r.modes[m].facets) + "; worst excess " +
                       generalText(v.worst, 3);
            row.push_back(c);
        }
        t.rows.push_back(row);
    }
    return t;
}

Table readinessTable(const DesignResult& r, const DesignTableOptions& o) {
    Table t;
    t.id = "planner_readiness";
    t.title = "Fault readiness";
    t.caption =
        "Fault readiness at T = " + twoDecimals(r.comparisonTime_s) + " s on the " + wrenchModelName(r.wrenchModel) +
        " wrench: the smallest signed margin [N | N m] of the planned wrench to each mode's admissible set over the "
        "mission (negative: the vehicle could not follow the plan after that fault at some moment).";
    t.columns = {{"planner", ""}};
    for (const ModeInfo& m : r.modes) t.columns.push_back({m.name, "N | N m"});
    for (const PlannerRun& run : r.atComparison) {
        if (!plannerSelected(run.name, o.planners)) continue;
        std::vector<TableCell> row = {textCell(run.name)};
        for (std::size_t m = 0; m < r.modes.size(); ++m)
            row.push_back(marginCell(worstReadiness(run, m), o.violationTolerance));
        t.rows.push_back(row);
    }
    return t;
}

Table rspComparisonTable(const DesignResult& r, const DesignTableOptions& o) {
    Table t;
    t.id = "rsp_comparison";
    t.title = "RSP vs RSP*";
    const PlannerRun* rsp = findComparisonRun(r, "RSP");
    const PlannerRun* star = findComparisonRun(r, "RSP*");
    if (rsp && !plannerSelected(rsp->name, o.planners)) rsp = nullptr;
    if (star && !plannerSelected(star->name, o.planners)) star = nullptr;
    t.caption = rsp || star
                    ? "RSP imposes the healthy set plus the fault inequalities RIP violates at T_d (the paper's single "
                      "selection of step (e)); RSP* adds, round by round, every selected-mode inequality its plan "
                      "still violates, at T = " +
                          twoDecimals(r.comparisonTime_s) +
                          " s, until none is violated (clean) or the plan becomes infeasible. Violations summed over "
                          "the modes of interest."
                    : "RSP and RSP* were not run.";
    t.columns = {{"planner", ""},
                 {"T_min", "s"},
                 {"rounds", ""},
                 {"feasible", ""},
                 {"e_R", "m"},
                 {"e_ψ", "rad"},
                 {"inequalities per sample", ""},
                 {"selected fault inequalities", ""},
                 {"violated pairs", ""},
                 {"violated samples (sum)", ""},
                 {"clean", ""}};
    int selected = 0;
    for (const auto& s : r.selected) selected += static_cast<int>(s.size());
    auto add = [&](const PlannerRun& p, TableCell tmin, int rounds, int selectedTotal, bool clean) {
        const int pairs = violatedPairs(p);
        t.rows.push_back({textCell(p.name), std::move(tmin), countCell(rounds), textCell(feasibleText(p.plan)),
                          generalCell(p.plan.eR_m), generalCell(p.plan.ePsi_rad), countCell(p.facetsPerSample),
                          countCell(selectedTotal),
                          numberCell(pairs, std::to_string(pairs), pairs ? CellTone::Bad : CellTone::Good),
                          countCell(violatedSamples(p)), textCell(clean ? "yes" : "no")});
    };
    // RSP* is planned at the comparison time only, RSP too when the design ran at a fixed time.
    if (rsp)
        add(*rsp, r.rsp && r.rsp->searched ? minimumTimeCell(r.rsp->tMin_s) : textCell("(at T)"), 0, selected,
            violatedPairs(*rsp) == 0);
    if (star)
        add(*star, textCell("(at T)"), static_cast<int>(r.rspStarRounds.size()),
            r.rspStarRounds.empty() ? selected : r.rspStarRounds.back().facetsTotal, r.rspStarClean);
    return t;
}

Table rspStarRoundsTable(const DesignResult& r) {
    Table t;
    t.id = "rsp_star_rounds";
    t.title = "RSP* rounds";
    t.caption = r.rspStarRounds.empty()
                    ? std::string("RSP* needed no extra round: ") +
                          (r.rspStarClean ? "RSP already violates no inequality of a selected mode."
                                          : "no round could improve on RSP.")
                    : std::string(
                          "RSP* rounds: inequalities added, selected in all, and violated (sample, inequality) "
                          "pairs of the selected modes left; ") +
                          (r.rspStarClean ? "the final plan is clean." : "violations remain.");
    t.columns = {{"round", ""},
                 {"inequalities added", ""},
                 {"inequalities selected", ""},
                 {"violated pairs", ""},
                 {"feasible", ""}};
    for (const RspStarRound& s : r.rspStarRounds)
        t.rows.push_back({countCell(s.round), countCell(s.facetsAdded), countCell(s.facetsTotal),
                          numberCell(s.violatedPairs, std::to_string(s.violatedPairs),
                                     s.violatedPairs ? CellTone::Bad : CellTone::Good),
                          textCell(s.feasible ? "yes" : "no")});
    return t;
}

Table designStepsTable(const DesignResult& r) {
    Table t;
    t.id = "design_steps";
    t.title = "Step log";
    t.caption = std::string("What each step of the design procedure (Sec. 5.3) found, on the ") +
                wrenchModelName(r.wrenchModel) + " wrench model.";
    t.columns = {{"#", ""}, {"what the step found", ""}};
    int k = 0;
    for (const std::string& s : r.steps) t.rows.push_back({countCell(++k), textCell(s)});
    return t;
}

Table wrenchModelTable(const DesignResult& linearised, const DesignResult& exact, const DesignTableOptions& o) {
    Table t;
    t.id = "wrench_model_comparison";
    t.title = "Both wrench models";
    t.caption = "Each planner designed on the linearised wrench (the paper's; compared at " +
                twoDecimals(linearised.comparisonTime_s) + " s) and on the exact wrench (flight-ready; at " +
                twoDecimals(exact.comparisonTime_s) +
                " s). Cost: T_min exact − T_min linearised, the time flight-readiness costs. Margin: the plan's "
                "smallest readiness margin over its samples and the modes of interest, on the wrench named; "
                "negative: outside a fault's set. –: not searched (RSP*) or none found.";
    t.columns = {{"planner", ""},
                 {"T_min linearised", "s"},
                 {"T_min exact", "s"},
                 {"cost of flight-readiness", "s"},
                 {"linearised plan, linearised wrench", "N | N m"},
                 {"linearised plan, exact wrench", "N | N m"},
                 {"exact plan, linearised wrench", "N | N m"},
                 {"exact plan, exact wrench", "N | N m"}};
    auto time = [](const std::optional<double>& v) { return v ? fixedCell(*v, 2) : textCell("–"); };
    auto margin = [&](double v, bool present) { return present ? marginCell(v, o.violationTolerance) : textCell("–"); };
    for (const WrenchModelRow& w : compareWrenchModels(linearised, exact)) {
        if (!plannerSelected(w.name, o.planners)) continue;
        TableCell cost = textCell("–");
        if (w.tMinLinearised_s && w.tMinExact_s) {
            const double c = *w.tMinExact_s - *w.tMinLinearised_s;
            const std::string seconds = fixedText(c, 2), percent = fixedText(100 * c / *w.tMinLinearised_s, 1);
            auto signedText = [](const std::string& t) {
                return t[0] == '-' || t.find_first_not_of("0.") == std::string::npos ? t : "+" + t;
            };
            cost = numberCell(c, signedText(seconds) + " (" + signedText(percent) + " %)");
        }
        t.rows.push_back({textCell(w.name), time(w.tMinLinearised_s), time(w.tMinExact_s), cost,
                          margin(w.linearisedPlanOnLinearised, w.inLinearised),
                          margin(w.linearisedPlanOnExact, w.inLinearised), margin(w.exactPlanOnLinearised, w.inExact),
                          margin(w.exactPlanOnExact, w.inExact)});
    }
    return t;
}

std::vector<Table> designTables(const DesignResult& r, const DesignTableOptions& o) {
    std::vector<Table> all = {minimumTimesTable(r, o),  comparisonTable(r, o), readinessTable(r, o),
                              rspComparisonTable(r, o), rspStarRoundsTable(r), designStepsTable(r)};
    all.erase(std::remove_if(all.begin(), all.end(), [](const Table& t) { return t.rows.empty(); }), all.end());
    return all;
}

}  // namespace mavrisk::planning
