#pragma once
// Smooth random test trajectories with analytic derivatives (tests of the exact flat wrench).
#include <Eigen/Core>
#include <cmath>
#include <random>
#include <vector>

#include "core/analysis/trajectory.h"

namespace mavrisk::testing {

// q_a(t) = c_a + sum_i A_ai sin(w_ai t + p_ai), analytic derivatives up to 4.
class SineTrajectory : public Trajectory {
public:
    struct Term {
        double amplitude, omega, phase;
    };
    Eigen::Vector4d offset = Eigen::Vector4d::Zero();
    std::vector<Term> terms[4];
    double duration() const override { return 100; }
    FlatOutputSample evaluate(double t) const override {
        FlatOutputSample s;
        s.t = t;
        for (int a = 0; a < 4; ++a) {
            s.q[a] = offset[a];
            for (const Term& k : terms[a]) {
                const double ph = k.omega * t + k.phase, sn = std::sin(ph), cs = std::cos(ph), w = k.omega;
                s.q[a] += k.amplitude * sn;
                s.dq[a] += k.amplitude * w * cs;
                s.d2q[a] -= k.amplitude * w * w * sn;
                s.d3q[a] -= k.amplitude * w * w * w * cs;
                s.d4q[a] += k.amplitude * w * w * w * w * sn;
            }
        }
        return s;
    }
};

// Random smooth trajectory; `horizontalAccel` sets the horizontal acceleration (17 m/s^2 ~ 60 deg
// tilt).
inline SineTrajectory randomTrajectory(std::mt19937& rng, double horizontalAccel, double yawAmplitude) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    SineTrajectory tr;
    tr.offset = Eigen::Vector4d(0, 0, 10, 0.3);
    for (int a = 0; a < 4; ++a)
        for (int i = 0; i < 2; ++i) {
            const double w = 0.6 + 1.4 * u(rng);
            double amp = a < 2 ? horizontalAccel / (w * w) / 2 : (a == 2 ? 2.0 / (w * w) : yawAmplitude);
            tr.terms[a].push_back({amp * (0.5 + u(rng)), w, 6.28 * u(rng)});
        }
    return tr;
}

}  // namespace mavrisk::testing
