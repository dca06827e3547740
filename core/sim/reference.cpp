#include "core/sim/reference.h"

#include <cmath>

#include "core/analysis/time_scaling.h"
#include "core/base/errors.h"

namespace mavrisk::sim {

namespace {

class HoldTrajectory final : public Trajectory {
public:
    HoldTrajectory(const Eigen::Vector4d& q, double duration) : duration_(duration) { sample_.q = q; }
    double duration() const override { return duration_; }
    FlatOutputSample evaluate(double t) const override {
        FlatOutputSample s = sample_;
        s.t = t;
        return s;
    }

private:
    double duration_;
    FlatOutputSample sample_;
};

// branch(t - start) + the decaying quintic of the join (Hermite basis: value, slope and curvature
// 1 at s = 0, all three 0 at s = 1).
class RejoinedTrajectory final : public Trajectory {
public:
    RejoinedTrajectory(std::shared_ptr<const Trajectory> branch, double start, const FlatOutputSample& from, double at,
                       double blend)
        : branch_(std::move(branch)), start_(start), at_(at), blend_(blend) {
        const FlatOutputSample b = branch_->evaluate(at - start);
        d0_ = from.q - b.q;
        d1_ = from.dq - b.dq;
        d2_ = from.d2q - b.d2q;
    }
    double duration() const override { return start_ + branch_->duration(); }
    FlatOutputSample evaluate(double t) const override {
        FlatOutputSample s = branch_->evaluate(t - start_);
        s.t = t;
        const double tau = t - at_;
        if (!(blend_ > 0) || tau >= blend_ || tau < 0) return s;
        const double B = blend_, x = tau / B;
        // H0 = 1 - 10x^3 + 15x^4 - 6x^5, H1 = x - 6x^3 + 8x^4 - 3x^5, H2 = (x^2 - 3x^3 + 3x^4 - x^5) / 2:
        // their derivatives 0..4 in x.
        const double x2 = x * x, x3 = x2 * x, x4 = x3 * x, x5 = x4 * x;
        const double h0[5] = {1 - 10 * x3 + 15 * x4 - 6 * x5, -30 * x2 + 60 * x3 - 30 * x4,
                              -60 * x + 180 * x2 - 120 * x3, -60 + 360 * x - 360 * x2, 360 - 720 * x};
        const double h1[5] = {x - 6 * x3 + 8 * x4 - 3 * x5, 1 - 18 * x2 + 32 * x3 - 15 * x4,
                              -36 * x + 96 * x2 - 60 * x3, -36 + 192 * x - 180 * x2, 192 - 360 * x};
        const double h2[5] = {0.5 * (x2 - 3 * x3 + 3 * x4 - x5), 0.5 * (2 * x - 9 * x2 + 12 * x3 - 5 * x4),
                              0.5 * (2 - 18 * x + 36 * x2 - 20 * x3), 0.5 * (-18 + 72 * x - 60 * x2),
                              0.5 * (72 - 120 * x)};
        Eigen::Vector4d* out[5] = {&s.q, &s.dq, &s.d2q, &s.d3q, &s.d4q};
        double scale = 1;  // d^k/dt^k = B^-k d^k/dx^k
        for (int k = 0; k < 5; ++k) {
            *out[k] += scale * (h0[k] * d0_ + B * h1[k] * d1_ + B * B * h2[k] * d2_);
            scale /= B;
        }
        return s;
    }

private:
    std::shared_ptr<const Trajectory> branch_;
    double start_, at_, blend_;
    Eigen::Vector4d d0_, d1_, d2_;
};

}  // namespace

std::shared_ptr<const Trajectory> makeRejoinedTrajectory(std::shared_ptr<const Trajectory> branch, double branchStart_s,
                                                         const FlatOutputSample& from, double at_s, double blend_s) {
    if (!branch) throw ValidationError("contingency.branch", "has no trajectory");
    if (!std::isfinite(branchStart_s) || !std::isfinite(at_s) || at_s < branchStart_s)
        throw ValidationError("contingency.switch_time", "must be finite and not before the branch starts");
    if (!(blend_s >= 0) || !std::isfinite(blend_s))
        throw ValidationError("contingency.blend", "must be non-negative and finite");
    return std::make_shared<RejoinedTrajectory>(std::move(branch), branchStart_s, from, at_s, blend_s);
}

std::unique_ptr<Trajectory> makeHoldTrajectory(const Eigen::Vector4d& q, double duration_s) {
    if (!q.allFinite()) throw ValidationError("hold.position", "must be finite");
    if (!std::isfinite(duration_s) || duration_s <= 0) throw ValidationError("hold.duration", "must be positive");
    return std::make_unique<HoldTrajectory>(q, duration_s);
}

std::vector<double> vivianiWaypointTimes(const VivianiCurveParams& params, int count) {
    if (count < 2) throw ValidationError("waypoints", "need at least 2 waypoints, got " + std::to_string(count));
    std::vector<double> times;
    times.reserve(count);
    // s(t) = 4 pi sigma(t / T), so s_i = 4 pi i / (count - 1) is reached at t_i = T sigma^-1(i / (count - 1)).
    for (int i = 0; i < count; ++i) times.push_back(params.duration_s * smoothStep9Inverse(double(i) / (count - 1)));
    return times;
}

}  // namespace mavrisk::sim
