// The campaign engine: Wilson intervals, flights against direct plan flights, readiness margins
// against the stored readiness map, determinism over thread counts, shards merged byte for byte,
// merge refusals, ideal detection, cancellation. Small: an 8 s plan of a 3 m Viviani curve.
#include <QtTest>

#include <functional>
#include <nlohmann/json.hpp>

#include "core/analysis/airframe.h"
#include "core/campaign/campaign.h"
#include "core/planning/mission_json.h"
#include "core/project/campaign_json.h"
#include "core/project/flight.h"
#include "core/project/project.h"

using namespace mavrisk;
using namespace mavrisk::campaign;

namespace {

Project moderateProject() {
    Project p = projectFromPreset(*findPreset("octo-ppnnppnn"));
    p.mission = planning::missionFromJson(nlohmann::json::parse(R"({"duration": 8,
        "generator": {"type": "viviani", "radius": 3, "base_height": 10, "waypoints": 11}})"));
    return p;
}

// The moderate project with the bundled projects' rotor drag and rolling moment (RotorS / PX4 x500).
Project draggedProject() {
    Project p = moderateProject();
    p.airframe.aerodynamics.rotorDragCoefficient = 8.06428e-5;
    p.airframe.aerodynamics.rollingMomentCoefficient = 1e-6;
    return p;
}

// RIP and RSP... at a fixed 8 s over modes M1 and M3 (no minimum-time searches: fast).
const planning::StoredDesign& design() {
    static const planning::StoredDesign d = [] {
        const Project p = moderateProject();
        planning::DesignSettings ds;
        ds.modes = {parseFaultSpec("M1", 8), parseFaultSpec("M3", 8)};
        ds.fixedTime_s = 8.0;
        return runProjectDesign(p, ds);
    }();
    return d;
}

CampaignSettings small() {
    CampaignSettings s;
    s.planners = {"RIP", "RCP M3"};
    s.times = 3;
    s.threads = 2;
    return s;  // modes: the design's (M1, M3): 2 plans x 2 modes x 3 times = 12 flights
}

std::string text(const Project& p, const CampaignResult& r) {
    return campaignJsonText(r, campaignInputsJson(p, true, r));
}

CampaignPart part(const std::string& text, const std::string& name) {
    return campaignPartFromJson(nlohmann::json::parse(text), name);
}

// Cancels at its 40th poll: inside the first flights (each polls every 256 steps), whatever the timing.
struct CancelAfterPolls : ProgressSink {
    mutable std::atomic<int> polls{0};
    void report(double, std::string_view) override {}
    bool isCancelled() const override { return ++polls > 40; }
};

}  // namespace

class TestCampaign : public QObject {
    Q_OBJECT
private slots:
    void wilsonIntervals() {
        const Proportion half = wilson(5, 10);
        QCOMPARE(half.fraction, 0.5);
        QVERIFY(std::abs(half.low - 0.236593) < 1e-6 && std::abs(half.high - 0.763407) < 1e-6);
        const Proportion all = wilson(10, 10);
        QVERIFY(std::abs(all.low - 0.722467) < 1e-6);
        QCOMPARE(all.high, 1.0);
        const Proportion none = wilson(0, 4);
        QCOMPARE(none.low, 0.0);
        QVERIFY(std::abs(none.high - 0.489891) < 1e-6);
        QCOMPARE(wilson(0, 0).trials, 0);
    }

    void flightsMatchDirectPlanFlights() {
        const Project p = moderateProject();
        const CampaignResult r = runCampaign(p, design(), small());
        QCOMPARE(r.totalFlights, std::size_t(12));
        QCOMPARE(int(r.flights.size()), 12);
        QCOMPARE(r.modes, (std::vector<std::string>{"M1", "M3"}));
        QCOMPARE(r.plans[1].planner, std::string("RCP M3"));
        // Flight 4: plan RIP, mode M3 (index 1), time index 1: t = 1.5 T / 3 = T / 2.
        const FlightOutcome& f = r.flights[4];
        QCOMPARE(f.plan, 0);
        QCOMPARE(f.mode, 1);
        const planning::PlannerRun* rip = planning::findComparisonRun(design().result, "RIP");
        QCOMPARE(f.faultTime_s, rip->plan.duration_s * 1.5 / 3);
        // The same flight set up by hand through the core's plan-flight call.
        sim::SimulationSettings s = planFlightSettings(p);
        s.noise.seed = f.noiseSeed;
        const sim::SimulationResult direct =
            flyPlan(p.airframe, planFlight(p, *rip, {{.time_s = f.faultTime_s, .rotor = 2, .capacity = 0.0}}, s));
        QCOMPARE(f.outcome == Outcome::Crashed, direct.crashed);
        double maxAfter = 0;
        for (const auto& x : direct.samples)
            if (x.t_s >= f.faultTime_s) maxAfter = std::max(maxAfter, x.positionError_m.norm());
        QCOMPARE(f.maxErrorAfter_m, maxAfter);
        QVERIFY(f.thetaSettling_s.has_value() ==
                (!direct.metrics.settling.empty() && direct.metrics.settling[0].faultedSettled));
        // The margin between the stored readiness map's two neighbouring samples, linearly.
        const auto& samples = rip->plan.samples;
        std::size_t k = 0;
        while (samples[k + 1].t <= f.faultTime_s) ++k;
        const std::size_t m3 = 1;  // the design's modes: M1, M3
        const double w = (f.faultTime_s - samples[k].t) / (samples[k + 1].t - samples[k].t);
        const double expected = rip->readiness[k][m3] + w * (rip->readiness[k + 1][m3] - rip->readiness[k][m3]);
        QVERIFY2(std::abs(f.margin - expected) < 1e-9, qPrintable(QString::number(f.margin - expected)));

        // Aggregates: counts add up, the confusion table covers every flight.
        for (const PlanSummary& ps : r.plans) {
            QCOMPARE(ps.overall.flights, 6);
            QCOMPARE(ps.overall.survived + ps.overall.degraded + ps.overall.crashed, 6);
            const Confusion& c = ps.confusion;
            QCOMPARE(c.truePositive + c.falsePositive + c.falseNegative + c.trueNegative, 6);
            QCOMPARE(c.truePositive + c.falseNegative, ps.overall.survived);
            QCOMPARE(ps.perMode[0].flights + ps.perMode[1].flights, 6);
            QCOMPARE(ps.overall.survival.fraction, ps.overall.survived / 6.0);
        }
        qInfo("RIP survived %d/6, RCP M3 %d/6", r.plans[0].overall.survived, r.plans[1].overall.survived);
    }

    // Online contingency (stop branches, ideal detection): every detected fault switches to a branch,
    // the outcomes are judged against the branch's hold, and the result is the same for any thread
    // count and for shards merged, with its settings in the inputs.
    void contingencyCampaignIsDeterministicAndJudgedOnItsBranch() {
        const Project p = moderateProject();
        CampaignSettings s = small();
        s.detection = sim::DetectionSettings{.mode = sim::DetectionMode::Ideal};
        s.contingency.mode = ContingencyMode::Online;
        s.contingency.branch.tryContinue = false;
        s.threads = 1;
        const CampaignResult r = runCampaign(p, design(), s);
        const std::string one = text(p, r);
        int stopped = 0;
        for (const FlightOutcome& f : r.flights) {
            QVERIFY(f.branch.has_value());
            QVERIFY(*f.branch);  // ideal detection: every fault declared, a stop branch found
            stopped += f.outcome == Outcome::Stopped;
        }
        QVERIFY(stopped > 0);
        const PlanSummary& rip = r.plans[0];
        QCOMPARE(rip.overall.survival.successes, rip.overall.survived + rip.overall.stopped);
        QCOMPARE(rip.branchConfusion.truePositive + rip.branchConfusion.falsePositive, rip.overall.flights);
        const nlohmann::json j = nlohmann::json::parse(one);
        QCOMPARE(j.at("inputs").at("contingency").at("mode").get<std::string>(), std::string("online"));
        QCOMPARE(j.at("plans")[0].at("stopped").get<int>(), rip.overall.stopped);
        QVERIFY(j.at("plans")[0].contains("branch_confusion"));
        QVERIFY(j.at("flights")[0].contains("branch"));
        s.threads = 2;
        QCOMPARE(text(p, runCampaign(p, design(), s)), one);
        std::vector<CampaignPart> parts;
        for (int i = 0; i < 2; ++i) {
            CampaignSettings sh = s;
            sh.shardIndex = i;
            sh.shardCount = 2;
            parts.push_back(part(text(p, runCampaign(p, design(), sh)), "part" + std::to_string(i) + ".json"));
        }
        const MergedCampaign merged = mergeCampaignParts(parts);
        QCOMPARE(campaignJsonText(merged.result, merged.inputs), one);
        // Without contingency a file may not claim the stopped outcome.
        nlohmann::json off = nlohmann::json::parse(text(p, runCampaign(p, design(), small())));
        off["flights"][0]["outcome"] = "stopped";
        QVERIFY_THROWS_EXCEPTION(ValidationError, campaignPartFromJson(off, "off.json"));
    }

    // Keeping a ready plan: a flight whose plan stays in the detected mode's set from the detection
    // on flies as without contingency (the same flight to the last sample, recorded as a branch);
    // every other flight as online contingency without the option. In the inputs, read back.
    void keepingAReadyPlanFliesItAndBranchesElsewhere() {
        const Project p = moderateProject();
        CampaignSettings s = small();
        s.times = 5;
        s.detection = sim::DetectionSettings{.mode = sim::DetectionMode::Ideal};
        const CampaignResult off = runCampaign(p, design(), s);
        s.contingency.mode = ContingencyMode::Online;
        const CampaignResult online = runCampaign(p, design(), s);
        s.contingency.keepReadyPlan = true;
        const CampaignResult kept = runCampaign(p, design(), s);
        QCOMPARE(kept.flights.size(), off.flights.size());
        const double tolerance = planning::PlannerSettings{}.violationTolerance;
        int keptFlights = 0, branched = 0;
        for (std::size_t i = 0; i < kept.flights.size(); ++i) {
            const FlightOutcome& f = kept.flights[i];
            const planning::PlannerRun* run =
                planning::findComparisonRun(design().result, kept.plans[static_cast<std::size_t>(f.plan)].planner);
            const planning::ModeSet mode =
                planning::makeModeSet(p.airframe, kept.settings.modes[static_cast<std::size_t>(f.mode)]);
            // Ideal detection declares the fault at its time: the plan's readiness from then on decides.
            const bool ready =
                planning::readinessFrom(run->plan, mode, f.faultTime_s, planning::WrenchModel::Exact) >= -tolerance;
            const FlightOutcome& same = ready ? off.flights[i] : online.flights[i];
            QCOMPARE(f.outcome, same.outcome);
            QCOMPARE(f.maxErrorAfter_m, same.maxErrorAfter_m);
            QCOMPARE(f.rmsErrorAfter_m, same.rmsErrorAfter_m);
            if (ready) {
                QVERIFY(f.branch && *f.branch);  // the plan itself is the way out
                ++keptFlights;
            } else {
                QCOMPARE(f.branch, online.flights[i].branch);
                ++branched;
            }
        }
        QVERIFY2(keptFlights > 0 && branched > 0,
                 qPrintable(QStringLiteral("kept %1, branched %2").arg(keptFlights).arg(branched)));
        const std::string one = text(p, kept);
        nlohmann::json j = nlohmann::json::parse(one);
        QCOMPARE(j.at("inputs").at("contingency").at("keep_ready_plan").get<bool>(), true);
        QCOMPARE(part(one, "kept.json").result.settings.contingency.keepReadyPlan, true);
        j["inputs"]["contingency"].erase("keep_ready_plan");  // a file from before the option
        QCOMPARE(campaignPartFromJson(j, "old.json").result.settings.contingency.keepReadyPlan, false);
        j["inputs"]["contingency"]["keep_ready_plan"] = "yes";
        try {
            (void)campaignPartFromJson(j, "bad.json");
            QFAIL("keep_ready_plan \"yes\" was read");
        } catch (const ValidationError& e) {
            QVERIFY2(std::string(e.what()).find("keep_ready_plan") != std::string::npos, e.what());
        }
        qInfo("ready plan kept in %d flights, branched in %d", keptFlights, branched);
    }

    void deterministicOverThreadsAndShardsMergeByteForByte() {
        const Project p = moderateProject();
        CampaignSettings s = small();
        s.threads = 1;
        const std::string one = text(p, runCampaign(p, design(), s));
        s.threads = 3;
        QCOMPARE(text(p, runCampaign(p, design(), s)), one);

        std::vector<std::string> parts;
        for (int i = 0; i < 3; ++i) {
            CampaignSettings sh = s;
            sh.shardIndex = i;
            sh.shardCount = 3;
            const CampaignResult r = runCampaign(p, design(), sh);
            QCOMPARE(int(r.flights.size()), 4);
            for (const FlightOutcome& f : r.flights) QCOMPARE(int(f.index % 3), i);
            parts.push_back(text(p, r));
            QVERIFY(parts.back().find("\"shard\"") != std::string::npos);
        }
        const std::vector<CampaignPart> read = {part(parts[2], "c.json"), part(parts[0], "a.json"),
                                                part(parts[1], "b.json")};
        const MergedCampaign merged = mergeCampaignParts(read);
        QCOMPARE(campaignJsonText(merged.result, merged.inputs), one);

        // Refusals name the shard or the field.
        const auto refusal = [](const std::vector<CampaignPart>& ps) -> QString {
            try {
                mergeCampaignParts(ps);
            } catch (const ValidationError& e) {
                return QString::fromStdString(e.what());
            }
            return {};
        };
        QString m = refusal({read[0], read[1]});
        QVERIFY2(m.contains("shard 1/3 is missing"), qPrintable(m));
        m = refusal({read[0], read[1], read[2], read[1]});
        QVERIFY2(m.contains("shard 0/3 is given twice (a.json and a.json)"), qPrintable(m));
        CampaignSettings other = s;
        other.seed = 7;
        other.shardIndex = 1;
        other.shardCount = 3;
        const CampaignPart seeded = part(text(p, runCampaign(p, design(), other)), "seed7.json");
        m = refusal({read[0], read[1], seeded});
        QVERIFY2(m.startsWith("inputs.seed: seed7.json differs from c.json: 7 vs 1"), qPrintable(m));
        m = refusal({part(one, "whole.json"), read[0]});
        QVERIFY2(m.contains("whole.json is a whole campaign"), qPrintable(m));
    }

    void monteCarloDrawsByProbabilityAndRange() {
        const Project p = moderateProject();
        CampaignSettings s;
        s.planners = {"RIP"};
        s.sampling = Sampling::MonteCarlo;
        s.samples = 6;
        s.seed = 3;
        // Rotor 3 fails 9 times as often as rotor 1 (others never): only M1 and M3 can be drawn.
        s.modes = {parseFaultSpec("M1", 8), parseFaultSpec("M3", 8), parseFaultSpec("M5", 8)};
        s.rotorFailureProbability = {0.01, 0, 0.09, 0, 0, 0, 0, 0};
        s.capacity.kind = CapacityDistribution::Kind::Uniform;
        s.capacity.low = 0.2;
        s.capacity.high = 0.6;
        const CampaignResult r = runCampaign(p, design(), s);
        QCOMPARE(int(r.flights.size()), 6);
        const double T = r.plans[0].duration_s;
        for (const FlightOutcome& f : r.flights) {
            QVERIFY(f.mode != 2);
            QVERIFY(f.faultTime_s >= 0 && f.faultTime_s < T);
            QCOMPARE(int(f.capacities.size()), 1);
            QVERIFY(f.capacities[0] >= 0.2 && f.capacities[0] <= 0.6);
        }
        QVERIFY(r.flights[0].noiseSeed != r.flights[1].noiseSeed);
        // The same draws again (and for another plan: common random numbers).
        s.planners = {"RIP", "RSP"};
        const CampaignResult again = runCampaign(p, design(), s);
        for (int k = 0; k < 6; ++k) {
            QCOMPARE(again.flights[k].faultTime_s, r.flights[k].faultTime_s);
            QCOMPARE(again.flights[k + 6].mode, r.flights[k].mode);
            QCOMPARE(again.flights[k + 6].faultTime_s / again.plans[1].duration_s, r.flights[k].faultTime_s / T);
        }
    }

    void storedMonteCarloSettingsLoadBack() {
        // A stored Monte Carlo campaign keeps what it was flown with after save and load: seed,
        // mode probabilities, capacity range, degraded threshold (the dock's status names them).
        Project p = moderateProject();
        p.design = std::make_shared<const planning::StoredDesign>(design());
        CampaignSettings s;
        s.planners = {"RIP"};
        s.modes = {parseFaultSpec("M1", 8), parseFaultSpec("M3", 8)};
        s.sampling = Sampling::MonteCarlo;
        s.samples = 2;
        s.seed = 5;
        s.rotorFailureProbability = {0.01, 0, 0.09, 0, 0, 0, 0, 0};
        s.capacity = {CapacityDistribution::Kind::Uniform, 0.2, 0.6};
        s.degradedThreshold_m = 0.5;
        s.threads = 1;
        const CampaignResult r = runCampaign(p, *p.design, s);
        p.campaign = std::make_shared<const StoredCampaign>(makeStoredCampaign(p, r));
        const std::string text = projectToJsonText(p);
        const Project back = projectFromJsonText(text, "p.json");
        QVERIFY(back.campaign);
        const CampaignSettings& b = back.campaign->result.settings;
        QCOMPARE(b.sampling, Sampling::MonteCarlo);
        QCOMPARE(b.samples, 2);
        QCOMPARE(b.seed, std::uint64_t(5));
        QVERIFY(b.rotorFailureProbability == s.rotorFailureProbability);
        QCOMPARE(b.capacity.kind, CapacityDistribution::Kind::Uniform);
        QCOMPARE(b.capacity.low, 0.2);
        QCOMPARE(b.capacity.high, 0.6);
        QCOMPARE(b.degradedThreshold_m, 0.5);
        QCOMPARE(projectToJsonText(back), text);
        QVERIFY(campaignIsCurrent(back));
    }

    void idealDetectionBypassesTheEstimator() {
        const Project p = moderateProject();
        CampaignSettings s = small();
        s.planners = {"RIP"};
        s.modes = {parseFaultSpec("M3", 8)};
        s.times = 1;
        s.detection = sim::DetectionSettings{.mode = sim::DetectionMode::Ideal};
        const CampaignResult r = runCampaign(p, design(), s);
        QVERIFY(r.simulation.detection.mode == sim::DetectionMode::Ideal);
        QVERIFY(!r.flights[0].thetaSettling_s);  // no estimate to settle
        // The simulation with ideal detection: theta_hat is the true capacity before and after.
        sim::SimulationSettings st = planFlightSettings(p);
        st.detection.mode = sim::DetectionMode::Ideal;
        const planning::PlannerRun* rip = planning::findComparisonRun(design().result, "RIP");
        const sim::SimulationResult direct =
            flyPlan(p.airframe, planFlight(p, *rip, {{.time_s = 4.0, .rotor = 2, .capacity = 0.0}}, st));
        QVERIFY(direct.metrics.settling.empty());
        for (const auto& x : direct.samples) QCOMPARE(x.thetaHat, x.thetaTrue);
        QCOMPARE(direct.samples.back().thetaHat[2], 0.0);
        // Told at the fault time: one detection of rotor 3 at 4 s, and the time series shows it.
        QCOMPARE(int(direct.detections.size()), 1);
        QCOMPARE(direct.detections[0].rotor, 2);
        QCOMPARE(direct.detections[0].time_s, 4.0);
        for (const auto& x : direct.samples) QCOMPARE(bool(x.detected[2]), x.t_s >= 4.0 - 1e-9);
    }

    void badSettingsNameTheField() {
        const Project p = moderateProject();
        const auto message = [&](CampaignSettings s) -> QString {
            try {
                runCampaign(p, design(), s);
            } catch (const ValidationError& e) {
                return QString::fromStdString(e.what());
            }
            return {};
        };
        CampaignSettings s = small();
        s.times = 0;
        QVERIFY(message(s).startsWith("times: must be at least 1"));
        s = small();
        s.shardIndex = 3;
        s.shardCount = 2;
        QVERIFY(message(s).startsWith("shard: must be i/N"));
        s = small();
        s.planners = {"RIP", "RCP M7"};
        QVERIFY2(message(s).startsWith("planners[1]: no planner \"RCP M7\""), qPrintable(message(s)));
        s = small();
        s.modes = {FaultCase{{RotorFault{8, 0}}}};
        QVERIFY2(message(s).startsWith("modes[0]: rotor 9 does not exist"), qPrintable(message(s)));
        Project noMission = p;
        noMission.mission.reset();
        try {
            runCampaign(noMission, design(), small());
            QFAIL("a project without a mission was accepted");
        } catch (const ValidationError& e) {
            QCOMPARE(QString::fromStdString(e.field()), QString("mission"));
        }
    }

    // A grid over wind speed x turbulence: every condition meets every mode and time, the
    // per-wind table is the direct count of the flights, the file reads back to the same text
    // and a turbulent flight flown again from its stored wind gives the same outcome.
    void windGridTablesRoundTripAndCaseFlights() {
        Project p = draggedProject();
        p.design = std::make_shared<const planning::StoredDesign>(design());
        CampaignSettings s = small();
        s.planners = {"RIP"};
        s.times = 2;
        s.wind = WindSweep{.speeds_mps = {0, 9}, .directions_deg = {0, 90}};
        s.wind->turbulence = {std::nullopt, sim::TurbulenceIntensity::Moderate};
        const CampaignResult r = runCampaign(p, *p.design, s);
        // 2 speeds x 2 directions x 2 levels x 2 modes x 2 times.
        QCOMPARE(int(r.flights.size()), 32);
        QCOMPARE(int(r.winds.size()), 4);
        QCOMPARE(int(r.plans[0].perWind.size()), 4);
        std::vector<int> flights(4, 0), survived(4, 0);
        for (const FlightOutcome& f : r.flights) {
            QVERIFY(f.wind);
            const int speed = f.wind->speed_mps == 9.0, turbulent = bool(f.wind->turbulence);
            QCOMPARE(f.windClass, 2 * speed + turbulent);
            QCOMPARE(f.wind->turbulenceSeed != 0, bool(turbulent));
            ++flights[2 * speed + turbulent];
            survived[2 * speed + turbulent] += f.outcome == Outcome::Survived;
        }
        for (int w = 0; w < 4; ++w) {
            const OutcomeCounts& c = r.plans[0].perWind[w];
            QCOMPARE(c.flights, 8);
            QCOMPARE(c.flights, flights[w]);
            QCOMPARE(c.survived, survived[w]);
            const Proportion direct = wilson(survived[w], flights[w]);
            QCOMPARE(c.survival.low, direct.low);
            QCOMPARE(c.survival.high, direct.high);
        }
        QCOMPARE(r.winds[3].speedLow_mps, 9.0);
        QVERIFY(r.winds[3].turbulence == sim::TurbulenceIntensity::Moderate);
        // The wind blows: at 9 m/s the error after the fault differs from the calm flight's.
        QVERIFY(r.flights[0].maxErrorAfter_m != r.flights[16].maxErrorAfter_m);

        const std::string one = text(p, r);
        const MergedCampaign back = mergeCampaignParts({part(one, "w.json")});
        QVERIFY(back.result.settings.wind == s.wind);
        QCOMPARE(campaignJsonText(back.result, back.inputs), one);
        for (std::size_t k = 0; k < r.flights.size(); ++k) QVERIFY(back.result.flights[k].wind == r.flights[k].wind);
        QVERIFY(campaignCsv(r).find(",wind_speed [m/s],wind_direction [deg],turbulence,turbulence_seed\n") !=
                std::string::npos);

        // Stored in the project, flown again: the same outcome and error (moderate, 9 m/s, 90 deg).
        p.campaign = std::make_shared<const StoredCampaign>(makeStoredCampaign(p, r));
        const Project loaded = projectFromJsonText(projectToJsonText(p), "p.json");
        const FlightOutcome& windy = loaded.campaign->result.flights[31];
        QCOMPARE(windy.wind->direction_deg, 90.0);
        const PlanFlight again = campaignCaseFlight(loaded, *loaded.design, loaded.campaign->result, windy);
        QVERIFY(again.settings.air.enabled && again.settings.air.turbulence.enabled);
        QVERIFY(std::abs(again.settings.air.wind_mps.y() - 9.0) < 1e-12 &&
                std::abs(again.settings.air.wind_mps.x()) < 1e-12);
        FlightOutcome judged = windy;
        judgeFlight(flyPlan(loaded.airframe, again), s.degradedThreshold_m, judged);
        QCOMPARE(judged.outcome, r.flights[31].outcome);
        QCOMPARE(judged.maxErrorAfter_m, r.flights[31].maxErrorAfter_m);
    }

    // A grid's flights meet exactly the listed winds, speed-major, then direction, then turbulence,
    // each condition with the calm campaign's modes and times; the shards of a windy campaign merge
    // into the one-process file; a calm-turbulence flight's recorded wind is its FlightWind.
    void windGridEnumerationShardsAndFlownWind() {
        const Project p = draggedProject();
        CampaignSettings s = small();  // RIP, RCP M3 x M1, M3 x 3 times
        s.times = 2;
        s.threads = 2;
        const CampaignResult calm = runCampaign(p, design(), s);
        const std::vector<double> speeds = {3, 0}, directions = {45, 270};
        s.wind = WindSweep{.speeds_mps = speeds, .directions_deg = directions};
        s.wind->turbulence = {std::nullopt, sim::TurbulenceIntensity::Light};
        const CampaignResult r = runCampaign(p, design(), s);
        QCOMPARE(int(r.totalFlights), 2 * 8 * 4);
        QCOMPARE(int(r.flights.size()), 64);
        for (std::size_t k = 0; k < r.flights.size(); ++k) {
            const FlightOutcome& f = r.flights[k];
            const std::size_t plan = k / 32, c = k % 32, w = c / 4;
            QCOMPARE(f.index, k);
            QCOMPARE(std::size_t(f.plan), plan);
            QVERIFY(f.wind);
            QCOMPARE(f.wind->speed_mps, speeds[w / 4]);
            QCOMPARE(f.wind->direction_deg, directions[w / 2 % 2]);
            QVERIFY(f.wind->turbulence == s.wind->turbulence[w % 2]);
            QCOMPARE(f.windClass, int(w / 4 * 2 + w % 2));  // directions pooled
            const FlightOutcome& same = calm.flights[plan * 4 + c % 4];
            QCOMPARE(f.mode, same.mode);
            QCOMPARE(f.faultTime_s, same.faultTime_s);
            QVERIFY(f.capacities == same.capacities);
        }
        // Per-wind aggregates: the recount of the flights, per plan.
        for (std::size_t plan = 0; plan < 2; ++plan)
            for (std::size_t w = 0; w < r.winds.size(); ++w) {
                int flights = 0, survived = 0, degraded = 0, crashed = 0;
                for (const FlightOutcome& f : r.flights)
                    if (std::size_t(f.plan) == plan && std::size_t(f.windClass) == w) {
                        ++flights;
                        survived += f.outcome == Outcome::Survived;
                        degraded += f.outcome == Outcome::Degraded;
                        crashed += f.outcome == Outcome::Crashed;
                    }
                const OutcomeCounts& c = r.plans[plan].perWind[w];
                QCOMPARE(c.flights, 8);
                QCOMPARE(c.flights, flights);
                QCOMPARE(c.survived, survived);
                QCOMPARE(c.degraded, degraded);
                QCOMPARE(c.crashed, crashed);
                QCOMPARE(c.survival.fraction, wilson(survived, flights).fraction);
            }

        const std::string one = text(p, r);
        std::vector<CampaignPart> parts;
        for (int i = 0; i < 3; ++i) {
            CampaignSettings sh = s;
            sh.shardIndex = i;
            sh.shardCount = 3;
            parts.push_back(part(text(p, runCampaign(p, design(), sh)), "w" + std::to_string(i) + ".json"));
        }
        const MergedCampaign merged = mergeCampaignParts({parts[1], parts[2], parts[0]});
        QCOMPARE(campaignJsonText(merged.result, merged.inputs), one);

        // The flight flies in its wind: 3 m/s towards 45 deg, no turbulence, at every sample.
        const FlightOutcome& steady = r.flights[0];
        QVERIFY(!steady.wind->turbulence);
        const sim::SimulationResult flown = flyPlan(p.airframe, campaignCaseFlight(p, design(), r, steady));
        QVERIFY(flown.samples.size() > 100);
        const double a = 45 * 3.14159265358979323846 / 180;
        for (const sim::SimulationSample& x : flown.samples) {
            QVERIFY(std::abs(x.wind_mps.x() - 3 * std::cos(a)) < 1e-12);
            QVERIFY(std::abs(x.wind_mps.y() - 3 * std::sin(a)) < 1e-12);
            QCOMPARE(x.wind_mps.z(), 0.0);
        }
        // ... and the turbulent one in the same mean wind with fluctuations on it.
        const FlightOutcome& gusty = r.flights[4];
        QVERIFY(gusty.wind->turbulence && gusty.wind->speed_mps == 3 && gusty.wind->direction_deg == 45);
        const sim::SimulationResult rough = flyPlan(p.airframe, campaignCaseFlight(p, design(), r, gusty));
        double largest = 0;
        for (const sim::SimulationSample& x : rough.samples)
            largest = std::max(largest, (x.wind_mps - Eigen::Vector3d(3 * std::cos(a), 3 * std::sin(a), 0)).norm());
        QVERIFY2(largest > 0.05, qPrintable(QString::number(largest)));
    }

    // Monte Carlo wind: draws inside the ranges, the fault draws those of the campaign without
    // wind, the same result on 1 and 3 threads, the bins counting every flight once.
    void monteCarloWindDrawsDeterministicOverThreads() {
        const Project p = draggedProject();
        CampaignSettings s;
        s.planners = {"RIP"};
        s.sampling = Sampling::MonteCarlo;
        s.samples = 8;
        s.seed = 4;
        s.threads = 1;
        const CampaignResult calm = runCampaign(p, design(), s);
        s.wind = WindSweep{
            .speedLow_mps = 2, .speedHigh_mps = 9, .directionLow_deg = 90, .directionHigh_deg = 180, .speedBins = 3};
        s.wind->turbulence = {std::nullopt, sim::TurbulenceIntensity::Light};
        const CampaignResult one = runCampaign(p, design(), s);
        s.threads = 3;
        const CampaignResult three = runCampaign(p, design(), s);
        QCOMPARE(text(p, three), text(p, one));
        QCOMPARE(int(one.winds.size()), 6);
        int counted = 0;
        for (const OutcomeCounts& c : one.plans[0].perWind) counted += c.flights;
        QCOMPARE(counted, 8);
        bool bothLevels[2] = {false, false};
        for (std::size_t k = 0; k < one.flights.size(); ++k) {
            const FlightOutcome& f = one.flights[k];
            QVERIFY(f.wind->speed_mps >= 2 && f.wind->speed_mps < 9);
            QVERIFY(f.wind->direction_deg >= 90 && f.wind->direction_deg < 180);
            const WindClass& c = one.winds[static_cast<std::size_t>(f.windClass)];
            QVERIFY(f.wind->speed_mps >= c.speedLow_mps && f.wind->speed_mps <= c.speedHigh_mps);
            QVERIFY(c.turbulence == f.wind->turbulence);
            bothLevels[bool(f.wind->turbulence)] = true;
            QCOMPARE(f.mode, calm.flights[k].mode);
            QCOMPARE(f.faultTime_s, calm.flights[k].faultTime_s);
            QCOMPARE(f.noiseSeed, calm.flights[k].noiseSeed);
        }
        QVERIFY(bothLevels[0] && bothLevels[1]);
        QVERIFY(one.flights[0].wind->speed_mps != one.flights[1].wind->speed_mps);
    }

    void badWindSettingsNameTheField() {
        const auto message = [](CampaignSettings s) -> QString {
            try {
                validateCampaignSettings(s, 8);
            } catch (const ValidationError& e) {
                return QString::fromStdString(e.what());
            }
            return {};
        };
        CampaignSettings s = small();
        s.wind = WindSweep{};
        QCOMPARE(message(s), QString("wind.speeds: needs at least one value"));
        s.wind->speeds_mps = {0, 51};
        QCOMPARE(message(s), QString("wind.speeds[1]: must be in [0, 50] m/s, got 51"));
        s.wind->speeds_mps = {5, 5};
        QCOMPARE(message(s), QString("wind.speeds[1]: repeats 5 (values must be distinct)"));
        s.wind->speeds_mps = {5};
        s.wind->directions_deg = {360};
        QCOMPARE(message(s), QString("wind.directions[0]: must be in [0, 360) deg, got 360"));
        s.wind->directions_deg = {0};
        s.wind->turbulence = {sim::TurbulenceIntensity::Light, sim::TurbulenceIntensity::Light};
        QCOMPARE(message(s), QString("wind.turbulence[1]: repeats light"));
        s.wind->turbulence.clear();
        QCOMPARE(message(s), QString("wind.turbulence: needs at least one level (none for calm air)"));
        s = small();
        s.sampling = Sampling::MonteCarlo;
        s.samples = 2;
        s.wind = WindSweep{.speedLow_mps = 8, .speedHigh_mps = 3};
        QCOMPARE(message(s), QString("wind.speed_range: needs low <= high, got [8, 3]"));
        s.wind->speedHigh_mps = 9;
        s.wind->speedBins = 0;
        QCOMPARE(message(s), QString("wind.speed_bins: must be 1..100, got 0"));
        // In a file: the path under inputs.
        const Project p = moderateProject();
        CampaignSettings g = small();
        g.planners = {"RIP"};
        g.times = 1;
        g.modes = {parseFaultSpec("M1", 8)};
        g.wind = WindSweep{.speeds_mps = {4}};
        nlohmann::json j = nlohmann::json::parse(text(p, runCampaign(p, design(), g)));
        j["inputs"]["wind"]["speeds"] = {-1};
        try {
            campaignPartFromJson(j, "bad.json");
            QFAIL("a negative wind speed was read");
        } catch (const ValidationError& e) {
            QCOMPARE(QString::fromStdString(e.what()),
                     QString("bad.json: inputs.wind.speeds[0]: must be in [0, 50] m/s, got -1"));
        }
        j["inputs"]["wind"]["speeds"] = {4};
        j["flights"][0]["turbulence"] = "gale";
        try {
            campaignPartFromJson(j, "bad.json");
            QFAIL("an unknown turbulence level was read");
        } catch (const ValidationError& e) {
            QVERIFY2(
                QString::fromStdString(e.what()).startsWith("bad.json: flights[0].turbulence: must be none, light"),
                e.what());
        }
    }

    // The project's campaign block (the Campaign dock's wind dimensions): saved and read back, every
    // key required and checked with its field path; a turbulent flight needs its turbulence seed.
    void campaignWindBlockReadKeyByKey() {
        Project p = moderateProject();
        p.campaignWind = WindSweep{.speeds_mps = {0, 5, 10},
                                   .directions_deg = {0, 90},
                                   .speedLow_mps = 2,
                                   .speedHigh_mps = 12,
                                   .directionLow_deg = 45,
                                   .directionHigh_deg = 135,
                                   .speedBins = 4};
        p.campaignWind->turbulence = {std::nullopt, sim::TurbulenceIntensity::Severe};
        const std::string saved = projectToJsonText(p);
        const Project back = projectFromJsonText(saved, "p.json");
        QVERIFY(back.campaignWind == p.campaignWind);
        QCOMPARE(projectToJsonText(back), saved);
        QVERIFY(!projectFromJsonText(projectToJsonText(moderateProject()), "p.json").campaignWind);

        const auto refusal = [&](const std::function<void(nlohmann::json&)>& edit) -> QString {
            nlohmann::json j = nlohmann::json::parse(saved);
            edit(j["campaign"]["wind"]);
            try {
                projectFromJsonText(j.dump(), "p.json");
            } catch (const ValidationError& e) {
                return QString::fromStdString(e.what());
            }
            return {};
        };
        QCOMPARE(refusal([](nlohmann::json& w) {
                     w["speeds"] = {5, 5};
                 }),
                 QString("p.json: campaign.wind.speeds[1]: repeats 5 (values must be distinct)"));
        QCOMPARE(refusal([](nlohmann::json& w) { w["speeds"] = {-1}; }),
                 QString("p.json: campaign.wind.speeds[0]: must be in [0, 50] m/s, got -1"));
        QCOMPARE(refusal([](nlohmann::json& w) {
                     w["directions"] = {0, 360};
                 }),
                 QString("p.json: campaign.wind.directions[1]: must be in [0, 360) deg, got 360"));
        QCOMPARE(refusal([](nlohmann::json& w) {
                     w["speed_range"] = {12, 2};
                 }),
                 QString("p.json: campaign.wind.speed_range: needs low <= high, got [12, 2]"));
        QVERIFY(refusal([](nlohmann::json& w) {
                    w["turbulence"] = {"none", "storm"};
                }).startsWith("p.json: campaign.wind.turbulence[1]: must be none, light"));
        QVERIFY(refusal([](nlohmann::json& w) { w.erase("speed_bins"); }).startsWith("p.json: campaign.wind"));
        QVERIFY(refusal([](nlohmann::json& w) { w["gusts"] = 1; }).contains("gusts"));

        // A turbulent flight of a stored part without its seed.
        CampaignSettings g = small();
        g.planners = {"RIP"};
        g.times = 1;
        g.modes = {parseFaultSpec("M1", 8)};
        g.wind = WindSweep{.speeds_mps = {4}};
        g.wind->turbulence = {sim::TurbulenceIntensity::Light};
        nlohmann::json j = nlohmann::json::parse(text(p, runCampaign(p, design(), g)));
        QVERIFY(j["flights"][0]["turbulence_seed"].is_number_unsigned());
        j["flights"][0]["turbulence_seed"] = nullptr;
        try {
            campaignPartFromJson(j, "t.json");
            QFAIL("a turbulent flight without its seed was read");
        } catch (const ValidationError& e) {
            QVERIFY2(QString::fromStdString(e.what()).startsWith("t.json: flights[0].turbulence_seed: must be a count"),
                     e.what());
        }
    }

    // results.campaign: saved and loaded key by key, text identical after the round trip, stale
    // when an input changes; every stored flight flown again through campaignCaseFlight gives the
    // same outcome (what the studio's click-to-fly relies on).
    void storedCampaignRoundTripStalenessAndCaseFlights() {
        Project p = moderateProject();
        p.design = std::make_shared<const planning::StoredDesign>(design());
        CampaignSettings cs = small();
        cs.planners = {"RIP"};
        cs.times = 2;
        const CampaignResult r = runCampaign(p, *p.design, cs);
        p.campaign = std::make_shared<const StoredCampaign>(makeStoredCampaign(p, r));
        QVERIFY(campaignIsCurrent(p));
        const std::string text = projectToJsonText(p);
        const Project back = projectFromJsonText(text, "p.json");
        QVERIFY(back.campaign);
        QVERIFY(campaignIsCurrent(back));
        QCOMPARE(projectToJsonText(back), text);
        QCOMPARE(back.campaign->result.settings.seed, r.settings.seed);
        QCOMPARE(int(back.campaign->result.flights.size()), 4);
        QCOMPARE(back.campaign->result.plans[0].overall.survived, r.plans[0].overall.survived);
        QCOMPARE(back.campaign->result.plans[0].confusion.trueNegative, r.plans[0].confusion.trueNegative);
        // The campaign file of the same inputs does not depend on a stored campaign (digest).
        {
            Project bare = back;
            bare.campaign.reset();
            QCOMPARE(campaignInputsJson(back, true, r), campaignInputsJson(bare, true, r));
        }

        // Stale after an input changes.
        Project edited = back;
        edited.airframe.mass_kg *= 1.01;
        QVERIFY(!campaignIsCurrent(edited));
        edited = back;
        edited.simulation = sim::SimulationSetup{};
        QVERIFY(!campaignIsCurrent(edited));
        edited = back;
        edited.design.reset();
        QVERIFY(!campaignIsCurrent(edited));

        // Bad stored campaigns are refused naming the field.
        const auto refused = [&](const std::function<void(nlohmann::json&)>& change) {
            nlohmann::json j = nlohmann::json::parse(text);
            change(j);
            try {
                projectFromJsonText(j.dump(), "p.json");
            } catch (const ValidationError& e) {
                return QString::fromStdString(e.what());
            }
            return QString();
        };
        QString m = refused([](nlohmann::json& j) { j["results"]["campaign"]["extra"] = 1; });
        QVERIFY2(m.contains("results.campaign.extra: is not a known field"), qPrintable(m));
        m = refused([](nlohmann::json& j) { j["results"]["campaign"]["result"]["flights"][1]["outcome"] = "fine"; });
        QVERIFY2(m.contains("flights[1].outcome: must be survived, degraded or crashed"), qPrintable(m));
        m = refused([](nlohmann::json& j) { j["results"]["campaign"]["result"]["flights"].erase(3); });
        QVERIFY2(m.contains("results.campaign.result.flights: holds 3 flights of total_flights 4"), qPrintable(m));
        m = refused([](nlohmann::json& j) {
            j["results"]["campaign"]["result"]["inputs"]["modes"][0]["faults"][0]["rotor"] = 9;
        });
        QVERIFY2(m.contains("modes[0]: rotor 9 does not exist"), qPrintable(m));
        m = refused([](nlohmann::json& j) { j["results"]["campaign"]["computed_from"].erase("design"); });
        QVERIFY2(m.contains("results.campaign.computed_from.design: is missing"), qPrintable(m));

        for (const FlightOutcome& f : back.campaign->result.flights) {
            const sim::SimulationResult flown =
                flyPlan(back.airframe, campaignCaseFlight(back, *back.design, back.campaign->result, f));
            FlightOutcome again = f;
            judgeFlight(flown, back.campaign->result.settings.degradedThreshold_m, again);
            QCOMPARE(again.outcome, f.outcome);
            QCOMPARE(again.maxErrorAfter_m, f.maxErrorAfter_m);
            QCOMPARE(again.rmsErrorAfter_m, f.rmsErrorAfter_m);
            QCOMPARE(again.crashTime_s, f.crashTime_s);
        }
    }

    void cancels() {
        const Project p = moderateProject();
        CancelFlag cancelled;
        cancelled.cancel();
        QVERIFY_THROWS_EXCEPTION(CancelledError, runCampaign(p, design(), small(), &cancelled));
        CancelAfterPolls later;
        QVERIFY_THROWS_EXCEPTION(CancelledError, runCampaign(p, design(), small(), &later));
        QVERIFY(later.polls.load() < 200);  // stopped inside the first flights, not after all 12
    }
};

QTEST_APPLESS_MAIN(TestCampaign)
#include "test_campaign.moc"
