// Geometry optimiser (core/optimise): the rotor description against the layout search's geometry,
// variables per symmetry, bad settings named, the findings of docs/findings.md checked by direct
// analysis (the radial tilt that makes the hexacopter PNPNPN fault tolerant, the cant that does not,
// seven rotors never fully actuated after a failure while eight are), the optimum re-analysed,
// determinism over thread counts and seeds, and cancel.
#include <QtTest>
#include <cmath>

#include "core/base/errors.h"
#include "core/optimise/geometry_optimiser.h"
#include "core/project/project.h"
#include "core/search/layout_search.h"
#include "tests/sanitizers.h"
#include "tests/test_paths.h"

using namespace test_paths;
using namespace mavrisk;
using namespace mavrisk::optimise;

namespace {

Airframe bundled(const char* id) { return loadProject(sourceTreePath("/projects/") + id + ".json").airframe; }

// The paper's parameters on a 7-rotor ring (the layout search's geometry, no bundled project has 7).
Airframe heptacopter() { return search::makeLayoutAirframe(7, "PNPNPNN", {}, search::defaultPhysicalParameters(7)); }

OptimiseSettings settingsFor(std::vector<VariableKind> vary, Symmetry symmetry) {
    OptimiseSettings s;
    s.vary = std::move(vary);
    s.symmetry = symmetry;
    return s;
}

// The layout with every variable at `value` (one variable per kind).
ExactAnalysis analysedAt(const Airframe& start, const OptimiseSettings& s, double value) {
    const std::vector<DesignVariable> v = designVariables(start, s);
    const std::vector<double> x(v.size(), value);
    return analyseLayout(withRotorGeometries(start, geometryOf(start, s, x)), s);
}

template <class F>
QString errorOf(F f) {
    try {
        f();
    } catch (const ValidationError& e) {
        return QString::fromStdString(e.what());
    }
    return {};
}

}  // namespace

class TestGeometryOptimiser : public QObject {
    Q_OBJECT
private slots:
    // Every rotor of the layout search's tilted frames has one description, and it rebuilds the rotor.
    void rotorDescriptionRebuildsTheFrame() {
        const search::PhysicalParameters p = search::defaultPhysicalParameters(6);
        const search::LayoutGeometry g{10, 20, 15};
        const Airframe a = search::makeLayoutAirframe(6, "PNPNPN", g, p);
        const std::vector<RotorGeometry> d = rotorGeometries(a);
        for (std::size_t k = 0; k < d.size(); ++k) {
            // The search's radial cant c with dihedral g is dihedral g - c here, its rise the height.
            QCOMPARE_LE(std::abs(d[k].dihedral_deg - (g.dihedral_deg - g.cant_deg)), 1e-9);
            QCOMPARE_LE(std::abs(d[k].cant_deg), 1e-9);
            QCOMPARE_LE(std::abs(d[k].armLength_m - p.armLength_m * std::cos(g.dihedral_deg * M_PI / 180)), 1e-12);
            QCOMPARE_LE(std::abs(d[k].height_m - p.armLength_m * std::sin(g.dihedral_deg * M_PI / 180)), 1e-12);
        }
        QCOMPARE_LE(std::abs(d[1].azimuth_deg - d[0].azimuth_deg - (60 - g.armOffset_deg)), 1e-9);
        const Airframe rebuilt = withRotorGeometries(a, d);
        for (std::size_t k = 0; k < d.size(); ++k) {
            QCOMPARE_LE((rebuilt.rotors[k].position_m - a.rotors[k].position_m).norm(), 1e-12);
            QCOMPARE_LE((rebuilt.rotors[k].axis.normalized() - a.rotors[k].axis.normalized()).norm(), 1e-12);
        }
        // Cant turns the axis about the arm: towards increasing azimuth, no radial component.
        std::vector<RotorGeometry> canted = rotorGeometries(bundled("hexa-pnpnpn"));
        canted[0].cant_deg = 30;
        const Airframe c = withRotorGeometries(bundled("hexa-pnpnpn"), canted);
        const double az = canted[0].azimuth_deg * M_PI / 180;
        const Eigen::Vector3d et(std::cos(az), -std::sin(az), 0), er(std::sin(az), std::cos(az), 0);
        QCOMPARE_LE(std::abs(c.rotors[0].axis.dot(et) - 0.5), 1e-12);
        QCOMPARE_LE(std::abs(c.rotors[0].axis.dot(er)), 1e-12);
    }

    void variablesPerSymmetry() {
        const Airframe hexa = bundled("hexa-pnpnpn");
        auto vars = designVariables(hexa, settingsFor({VariableKind::Cant}, Symmetry::Alternating));
        QCOMPARE(vars.size(), std::size_t(1));
        QCOMPARE(vars[0].rotors.size(), std::size_t(6));
        // +x on rotors 1, 3, 5 and -x on 2, 4, 6.
        const auto g = geometryOf(hexa, settingsFor({VariableKind::Cant}, Symmetry::Alternating), {12.0});
        QCOMPARE(g[0].cant_deg, 12.0);
        QCOMPARE(g[1].cant_deg, -12.0);
        QCOMPARE(g[4].cant_deg, 12.0);
        vars = designVariables(hexa,
                               settingsFor({VariableKind::ArmLength, VariableKind::OmegaMax}, Symmetry::Alternating));
        QCOMPARE(vars.size(), std::size_t(4));
        QCOMPARE(vars[0].start, 0.211);
        vars = designVariables(hexa, settingsFor({VariableKind::Cant, VariableKind::Azimuth}, Symmetry::None));
        QCOMPARE(vars.size(), std::size_t(12));
        // Mirror about x-z: the hexacopter's rotors at 0 and 180 deg lie on the plane (azimuth, cant fixed),
        // the others pair up.
        vars = designVariables(hexa, settingsFor({VariableKind::Azimuth, VariableKind::Height}, Symmetry::Mirror));
        QCOMPARE(vars.size(), std::size_t(2 + 4));
        const auto m = geometryOf(hexa, settingsFor({VariableKind::Azimuth, VariableKind::Height}, Symmetry::Mirror),
                                  {5.0, 7.0, 0.01, 0.02, 0.03, 0.04});
        const Airframe mirrored = withRotorGeometries(hexa, m);
        for (const Rotor& r : mirrored.rotors) {
            bool found = false;
            for (const Rotor& q : mirrored.rotors)
                found = found ||
                        (q.position_m - Eigen::Vector3d(r.position_m.x(), -r.position_m.y(), r.position_m.z())).norm() <
                            1e-12;
            QVERIFY(found);
        }
    }

    void badSettingsNamed() {
        const Airframe hexa = bundled("hexa-pnpnpn");
        auto s = settingsFor({VariableKind::Cant}, Symmetry::Alike);
        s.bounds = {{VariableKind::Cant, 20, -20}};
        QVERIFY(errorOf([&] { designVariables(hexa, s); }).startsWith("bounds.cant: lower 20 is not below upper -20"));
        s.bounds = {{VariableKind::Cant, -95, 20}};
        QVERIFY(errorOf([&] { designVariables(hexa, s); }).startsWith("bounds.cant:"));
        s.bounds.clear();
        s.propDiameter_m = 0.3;
        QVERIFY(errorOf([&] { designVariables(hexa, s); }).startsWith("prop_diameter: 0.3 m, but rotors 1 and 2"));
        s.propDiameter_m = 0;
        s.minHoverThrustRatio = 1.5;
        QVERIFY(errorOf([&] { designVariables(hexa, s); }).startsWith("min_hover_thrust_ratio:"));
        QVERIFY(errorOf([&] {
                    designVariables(hexa, settingsFor({VariableKind::Azimuth}, Symmetry::Alike));
                }).startsWith("symmetry: alike would turn every arm"));
        QVERIFY(errorOf([&] {
                    designVariables(heptacopter(), settingsFor({VariableKind::Cant}, Symmetry::Alternating));
                }).startsWith("symmetry: alternating needs an even rotor count"));
        QVERIFY(errorOf([&] { parseVariableKind("twist", "vary"); }).startsWith("vary: unknown variable 'twist'"));
        QVERIFY(errorOf([&] {
                    designVariables(hexa, settingsFor({VariableKind::Cant, VariableKind::Cant}, Symmetry::Alike));
                }).startsWith("vary: cant is listed twice"));
        auto full = settingsFor({VariableKind::Cant}, Symmetry::Alike);
        full.fullActuation = true;
        QVERIFY(errorOf([&] { designVariables(hexa, full); }).startsWith("full_actuation:"));
        // A mirror needs the start layout to be mirror symmetric.
        std::vector<RotorGeometry> g = rotorGeometries(hexa);
        g[1].azimuth_deg += 3;
        QVERIFY(errorOf([&] {
                    designVariables(withRotorGeometries(hexa, g), settingsFor({VariableKind::Cant}, Symmetry::Mirror));
                }).startsWith("symmetry: mirror: rotor 2 has no mirror image"));
    }

    // docs/findings.md "Geometry optimiser": a uniform radial tilt makes every single fault of the
    // hexacopter PNPNPN controllable at any angle above 0 (4-D); bracketed by direct analysis.
    void radialTiltMakesTheHexacopterFaultTolerant() {
        const Airframe hexa = bundled("hexa-pnpnpn");
        const auto s = settingsFor({VariableKind::Dihedral}, Symmetry::Alike);
        const ExactAnalysis flat = analysedAt(hexa, s, 0.0);
        QVERIFY(!flat.faultTolerant);
        QCOMPARE(flat.table.summary[1].marginal, 6);
        QCOMPARE_LE(std::abs(flat.evaluation.worstMargin), 1e-12);
        for (double tilt : {-0.5, 0.5}) {
            const ExactAnalysis tilted = analysedAt(hexa, s, tilt);
            QVERIFY(tilted.faultTolerant);
            QCOMPARE(tilted.table.summary[1].controllable, 6);
            QCOMPARE_GT(tilted.evaluation.worstMargin, 1e-5);
        }
        // The least tilt for a margin of 1e-6: below 0.5 deg, and the optimum re-analysed is fault tolerant.
        auto least = s;
        least.objective = ObjectiveKind::MinPower;
        least.minMargin = 1e-6;
        least.starts = 4;
        least.bounds = {{VariableKind::Dihedral, -45, 45}};
        const OptimiseResult r = runGeometryOptimisation(hexa, least);
        QVERIFY(r.feasible);
        QCOMPARE_LT(std::abs(r.values[0]), 0.5);
        QVERIFY(r.optimum.faultTolerant);
        QCOMPARE_GE(r.optimum.evaluation.worstMargin, 1e-6);
        // The largest worst single-fault margin a uniform tilt gives: 0.00902 at 34.2 deg.
        auto most = s;
        most.starts = 4;
        most.bounds = least.bounds;
        const OptimiseResult m = runGeometryOptimisation(hexa, most);
        QCOMPARE_GT(m.optimum.evaluation.worstMargin, 0.0090);
        QCOMPARE_LT(m.optimum.evaluation.worstMargin, 0.0091);
        QCOMPARE_GT(std::abs(m.values[0]), 33.0);
        QCOMPARE_LT(std::abs(m.values[0]), 35.5);
        // Re-analysis and the optimiser's own evaluation are the same engine.
        QCOMPARE(m.optimum.evaluation.objective, m.runs[std::size_t(m.bestRun)].objective);
        // Bracket of the optimum tilt by direct analysis: 1 deg either side is worse.
        const double best = m.values[0];
        QCOMPARE_LT(analysedAt(hexa, s, best - 1).evaluation.worstMargin, m.optimum.evaluation.worstMargin);
        QCOMPARE_LT(analysedAt(hexa, s, best + 1).evaluation.worstMargin, m.optimum.evaluation.worstMargin);
    }

    // Cant about the arm, alternating, gives the 4-D columns of a planar PNPNPN with other coefficients
    // (thrust b cos c, arm l - (d/b) tan c, drag d cos c + b l sin c): every single fault stays on the
    // boundary, whatever the angle.
    void alternatingCantLeavesTheHexacopterMarginal() {
        const Airframe hexa = bundled("hexa-pnpnpn");
        const auto s = settingsFor({VariableKind::Cant}, Symmetry::Alternating);
        for (double cant : {-30.0, -10.0, 10.0, 20.0, 30.0, 40.0}) {
            const ExactAnalysis a = analysedAt(hexa, s, cant);
            QVERIFY(!a.faultTolerant);
            QCOMPARE(a.table.summary[1].marginal, 6);
            QCOMPARE_LE(std::abs(a.evaluation.worstMargin), 1e-12);
        }
        // In 6-D five rotors cannot span the six wrench directions: no single fault keeps interior.
        auto s6 = s;
        s6.controllability.wrench = WrenchModel::Full6D;
        s6.fullActuation = true;
        const ExactAnalysis a = analysedAt(hexa, s6, 20.0);
        QCOMPARE(a.healthyClass, HoverClass::Controllable);
        for (const HoverAnalysis& h : a.table.cases)
            if (h.fault.order() == 1) QCOMPARE_LE(h.setDimension, 5);
        QVERIFY(!a.faultTolerant);
    }

    // Seven rotors: with cant and dihedral free per rotor no start finds a layout that stays fully
    // actuated (6-D wrench space, positive margin) after every single failure; eight rotors do.
    void sevenRotorsNeverEightRotorsFullyActuatedAfterAFailure() {
        auto s = settingsFor({VariableKind::Cant, VariableKind::Dihedral}, Symmetry::None);
        s.controllability.wrench = WrenchModel::Full6D;
        s.fullActuation = true;
        s.starts = 4;
        const OptimiseResult seven = runGeometryOptimisation(heptacopter(), s);
        QVERIFY(!seven.optimum.faultTolerant);
        for (const StartRun& run : seven.runs) QCOMPARE_LE(run.objective, 1e-12);
        const OptimiseResult eight = runGeometryOptimisation(bundled("octo-pnpnpnpn"), s);
        QVERIFY(eight.feasible);
        QVERIFY(eight.optimum.faultTolerant);
        QCOMPARE_GT(eight.optimum.evaluation.worstMargin, 0.1);
        for (const HoverAnalysis& h : eight.optimum.table.cases) {
            QCOMPARE(h.wrenchDimension, 6);
            if (h.fault.order() == 1) QCOMPARE(h.hoverClass, HoverClass::Controllable);
        }
        QVERIFY(!eight.start.faultTolerant);  // the planar ring actuates no lateral force
    }

    // The paper's two hexacopters on the plain ring, as the optimiser's start analysis sees them.
    void plainRingHexacopters() {
        const auto s = settingsFor({VariableKind::Dihedral}, Symmetry::Alike);
        const ExactAnalysis ppnnpn = analyseLayout(bundled("hexa-ppnnpn"), s);
        QCOMPARE(ppnnpn.table.summary[1].controllable, 4);
        QCOMPARE(ppnnpn.table.summary[1].stabilizable, 2);
        const ExactAnalysis pnpnpn = analyseLayout(bundled("hexa-pnpnpn"), s);
        QCOMPARE(pnpnpn.table.summary[1].controllable, 0);
        QCOMPARE(pnpnpn.table.summary[1].marginal, 6);
    }

    // The paper's octocopter PNPNPNPN: the arm-pair offset raises its worst double-fault margin.
    void octocopterDoubleFaultsByArmAzimuths() {
        const Airframe octo = bundled("octo-pnpnpnpn");
        auto s = settingsFor({VariableKind::Azimuth}, Symmetry::Alternating);
        s.objective = ObjectiveKind::WorstOrder;
        s.faultOrder = 2;
        s.starts = 8;
        const OptimiseResult r = runGeometryOptimisation(octo, s);
        QCOMPARE_LE(std::abs(r.start.evaluation.worstMargin - 0.0127), 5e-5);
        QCOMPARE_GT(r.optimum.evaluation.worstMargin, 0.0210);
        QVERIFY(r.optimum.faultTolerant);
        // Either side of the optimum offset by direct analysis: lower.
        QCOMPARE_LT(analysedAt(octo, s, r.values[0] - 1).evaluation.worstMargin, r.optimum.evaluation.worstMargin);
        QCOMPARE_LT(analysedAt(octo, s, r.values[0] + 1).evaluation.worstMargin, r.optimum.evaluation.worstMargin);
        // With 0.127 m props the pairs may come less close: a smaller gain, the discs just apart.
        auto props = s;
        props.propDiameter_m = 0.127;
        const OptimiseResult p = runGeometryOptimisation(octo, props);
        QVERIFY(p.feasible);
        QCOMPARE_GE(p.optimum.evaluation.minRotorDistance_m, 0.127);
        QCOMPARE_GT(p.optimum.evaluation.worstMargin, 0.0205);
        QCOMPARE_LT(p.optimum.evaluation.worstMargin, r.optimum.evaluation.worstMargin);
        // PPNNPPNN keeps its four yaw-losing doubles whatever the pair offset.
        const OptimiseResult q = runGeometryOptimisation(bundled("octo-ppnnppnn"), s);
        QCOMPARE_GT(q.optimum.evaluation.worstMargin, q.start.evaluation.worstMargin);
        QCOMPARE_LT(q.optimum.evaluation.worstMargin, 0.0);
        QCOMPARE(q.optimum.table.summary[2].stabilizable, 4);
    }

    // From PPNNPN an alternating cant brings the two yaw-losing single faults to the boundary, not inside.
    void alternatingCantBringsPpnnpnToTheBoundary() {
        const Airframe hexa = bundled("hexa-ppnnpn");
        auto s = settingsFor({VariableKind::Cant}, Symmetry::Alternating);
        s.starts = 4;
        const OptimiseResult r = runGeometryOptimisation(hexa, s);
        QCOMPARE_LE(std::abs(r.optimum.evaluation.worstMargin), 1e-9);
        QCOMPARE(r.optimum.table.summary[1].controllable + r.optimum.table.summary[1].marginal, 6);
        QVERIFY(!r.optimum.faultTolerant);
        QCOMPARE_LT(analysedAt(hexa, s, 0.0).evaluation.worstMargin, -0.03);
    }

    void sameResultForAnyThreadCountAndSeed() {
        MAVRISK_RELEASE_RUN_ONLY("three runs of the multi-start the other functions run, to compare their numbers");
        auto s = settingsFor({VariableKind::Cant, VariableKind::Dihedral}, Symmetry::Alternating);
        s.controllability.wrench = WrenchModel::Full6D;
        s.starts = 6;
        s.seed = 7;
        s.threads = 1;
        const OptimiseResult one = runGeometryOptimisation(bundled("octo-ppnnppnn"), s);
        s.threads = 2;
        const OptimiseResult two = runGeometryOptimisation(bundled("octo-ppnnppnn"), s);
        QCOMPARE(one.evaluations, two.evaluations);
        QCOMPARE(one.bestRun, two.bestRun);
        QVERIFY(one.values == two.values);
        for (std::size_t k = 0; k < one.runs.size(); ++k) {
            QVERIFY(one.runs[k].startValues == two.runs[k].startValues);
            QVERIFY(one.runs[k].history == two.runs[k].history);
        }
        s.seed = 8;
        const OptimiseResult other = runGeometryOptimisation(bundled("octo-ppnnppnn"), s);
        QVERIFY(other.runs[0].startValues == one.runs[0].startValues);  // the project's layout
        QVERIFY(other.runs[1].startValues != one.runs[1].startValues);
    }

    // The FMEA objective: each fault weighted by prod p_i (failed) prod (1 - p_j) (healthy).
    void fmeaWeightsTheFaultsByTheirProbability() {
        const Airframe hexa = bundled("hexa-ppnnpn");
        auto s = settingsFor({VariableKind::Cant}, Symmetry::Alike);
        s.objective = ObjectiveKind::Fmea;
        s.faultOrder = 2;
        const LayoutEvaluation equal = evaluateLayout(hexa, s);
        QCOMPARE(equal.margins.size(), std::size_t(6 + 15));
        double mean = 0;
        for (double m : equal.margins) mean += m / 21;
        QCOMPARE_LE(std::abs(equal.expectedMargin - mean), 1e-15);
        s.rotorFailureProbability = {0.01, 0.02, 0.03, 0.04, 0.05, 0.3};
        const LayoutEvaluation weighted = evaluateLayout(hexa, s);
        const std::vector<FaultCase> faults = objectiveFaults(6, s);
        double sum = 0, weights = 0;
        for (std::size_t i = 0; i < faults.size(); ++i) {
            double w = 1;
            for (int r = 0; r < 6; ++r) {
                bool failed = false;
                for (const RotorFault& f : faults[i].faults) failed = failed || f.rotor == r;
                w *= failed ? s.rotorFailureProbability[std::size_t(r)] : 1 - s.rotorFailureProbability[std::size_t(r)];
            }
            sum += w * weighted.margins[i];
            weights += w;
        }
        QCOMPARE_LE(std::abs(weighted.expectedMargin - sum / weights), 1e-15);
        QCOMPARE(weighted.objective, weighted.expectedMargin);
        QVERIFY(std::abs(weighted.expectedMargin - equal.expectedMargin) > 1e-4);  // rotor 6 (M6 loses yaw) weighs more
        s.rotorFailureProbability = {0.1, 0.1};
        QVERIFY(
            errorOf([&] { designVariables(hexa, s); }).startsWith("rotor_failure_probability: 2 values for 6 rotors"));
    }

    void infeasibleResultSaysWhy() {
        // Thrust ratio of at least 0.999 with a tilt of at least 10 deg: no layout meets it.
        auto s = settingsFor({VariableKind::Dihedral}, Symmetry::Alike);
        s.bounds = {{VariableKind::Dihedral, 10, 30}};
        s.minHoverThrustRatio = 0.999;
        s.starts = 2;
        const OptimiseResult r = runGeometryOptimisation(bundled("hexa-pnpnpn"), s);
        QVERIFY(!r.feasible);
        QVERIFY(QString::fromStdString(r.optimum.evaluation.infeasibility).startsWith("hover thrust ratio 0.98"));
        QCOMPARE(r.values[0], 10.0);  // the least violation
    }

    void cancelStops() {
        CancelFlag cancel;
        cancel.cancel();
        auto s = settingsFor({VariableKind::Cant}, Symmetry::Alike);
        QVERIFY_THROWS_EXCEPTION(CancelledError, runGeometryOptimisation(bundled("hexa-pnpnpn"), s, &cancel));
    }
};

QTEST_APPLESS_MAIN(TestGeometryOptimiser)
#include "test_geometry_optimiser.moc"
