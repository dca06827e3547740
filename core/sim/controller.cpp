#include "core/sim/controller.h"

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <cmath>
#include <numbers>

namespace mavrisk::sim {

namespace {

double wrapAngle(double a) { return std::remainder(a, 2 * std::numbers::pi); }

constexpr double kAliveCapacity = 0.05;  // below this the allocation's belief is "rotor dead"

}  // namespace

const char* attitudeReferenceName(AttitudeReference a) {
    return a == AttitudeReference::SmallAngle ? "small-angle" : "exact";
}

PdTrackingController::PdTrackingController(const Airframe& airframe, const PdGains& gains, AttitudeReference mode)
    : gains_(gains),
      mode_(mode),
      mass_kg_(airframe.mass_kg),
      gravity_mps2_(airframe.gravity_mps2),
      inertia_kgm2_(airframe.inertia_kgm2) {}

ControlOutput PdTrackingController::update(const FlatOutputSample& ref, const Measurement& meas) const {
    return mode_ == AttitudeReference::SmallAngle ? updateSmallAngle(ref, meas) : updateExact(ref, meas);
}

TiltReference tiltForAcceleration(const Eigen::Vector3d& accel, double psi, double g) {
    const double fz = std::max(accel.z() + g, 0.1 * g);
    const double c = std::cos(psi), s = std::sin(psi);
    const double fx = c * accel.x() + s * accel.y(), fy = -s * accel.x() + c * accel.y();  // Rz(-psi) f
    TiltReference t;
    t.theta = std::atan2(fx, fz);
    t.phi = std::atan2(-fy, std::hypot(fx, fz));
    t.specificForce = std::sqrt(fx * fx + fy * fy + fz * fz);
    return t;
}

ControlOutput PdTrackingController::updateExact(const FlatOutputSample& ref, const Measurement& meas) const {
    const double g = gravity_mps2_;
    ControlOutput out;
    const Eigen::Vector3d& e = meas.euler_rad;
    const EulerTrig c(e);
    const Eigen::Vector3d& w = meas.rates_radps;
    const double tth = c.sth / c.cth;
    const Eigen::Vector3d eulerDot(w[0] + c.sphi * tth * w[1] + c.cphi * tth * w[2], c.cphi * w[1] - c.sphi * w[2],
                                   (c.sphi * w[1] + c.cphi * w[2]) / c.cth);  // eqs. (5)-(6)

    // Vertical acceleration command of eq. (21); its jerk and snap are the reference's (feed-forward).
    const double ez = ref.q[2] - meas.position_m.z(), dez = ref.dq[2] - meas.velocity_mps.z();
    const double azCmd = ref.d2q[2] + gains_.kdZ * dez + gains_.kpZ * ez;

    // Horizontal acceleration and jerk the measured attitude produces when the thrust holds the
    // vertical command: (g + z''_cmd) Rz(psi) [tan theta, -tan phi / cos theta] and its derivative.
    Eigen::Matrix2d Rz;
    Rz << c.cpsi, -c.spsi, c.spsi, c.cpsi;
    const double tphi = c.sphi / c.cphi;
    const Eigen::Vector2d u(tth, -tphi / c.cth);
    const Eigen::Vector2d du(eulerDot[1] / (c.cth * c.cth),
                             -(eulerDot[0] / (c.cphi * c.cphi * c.cth) + tphi * tth * eulerDot[1] / c.cth));
    const Eigen::Vector2d Su(-u[1], u[0]);  // d/dpsi Rz = Rz S, S = [0 -1; 1 0]
    const double lift = g + azCmd;
    const Eigen::Vector2d accel = lift * Rz * u;
    const Eigen::Vector2d jerk = lift * Rz * (du + eulerDot[2] * Su) + ref.d3q[2] * Rz * u;

    const Eigen::Vector2d exy = ref.q.head<2>() - meas.position_m.head<2>();
    const Eigen::Vector2d dexy = ref.dq.head<2>() - meas.velocity_mps.head<2>();
    const Eigen::Vector2d d2exy = ref.d2q.head<2>() - accel;
    const Eigen::Vector2d d3exy = ref.d3q.head<2>() - jerk;
    const Eigen::Vector2d accelCmd = ref.d2q.head<2>() + gains_.kdXY * dexy + gains_.kpXY * exy;    // eq. (25)
    const Eigen::Vector2d jerkCmd = ref.d3q.head<2>() + gains_.kdXY * d2exy + gains_.kpXY * dexy;   // eq. (28)
    const Eigen::Vector2d snapCmd = ref.d4q.head<2>() + gains_.kdXY * d3exy + gains_.kpXY * d2exy;  // eq. (28)

    // Thrust-vector inversion along the commanded acceleration's Taylor curve (see the header).
    const Eigen::Vector3d a(accelCmd[0], accelCmd[1], azCmd);
    const Eigen::Vector3d j(jerkCmd[0], jerkCmd[1], ref.d3q[2]);
    const Eigen::Vector3d sn(snapCmd[0], snapCmd[1], ref.d4q[2]);
    const double psi = ref.q[3], dpsi = ref.dq[3], d2psi = ref.d2q[3];
    constexpr double kEps = 1e-3;  // [s]
    const TiltReference now = tiltForAcceleration(a, psi, g);
    const TiltReference ahead =
        tiltForAcceleration(a + kEps * j + 0.5 * kEps * kEps * sn, psi + kEps * dpsi + 0.5 * kEps * kEps * d2psi, g);
    const TiltReference behind =
        tiltForAcceleration(a - kEps * j + 0.5 * kEps * kEps * sn, psi - kEps * dpsi + 0.5 * kEps * kEps * d2psi, g);
    out.demanded[0] = mass_kg_ * now.specificForce;
    out.eulerRef_rad = {now.phi, now.theta, psi};

    // Desired attitude and its body rates / accelerations from the three rotations:
    // R0^T R+- = exp(+-e w(t +- e/2)), so w_d ~ (w(+1/2) + w(-1/2)) / 2, w_d' ~ (w(+1/2) - w(-1/2)) / e.
    const auto vee = [](const Eigen::Matrix3d& M) -> Eigen::Vector3d {  // of the antisymmetric part
        return {0.5 * (M(2, 1) - M(1, 2)), 0.5 * (M(0, 2) - M(2, 0)), 0.5 * (M(1, 0) - M(0, 1))};
    };
    const Eigen::Matrix3d Rd = rotationZYX(out.eulerRef_rad);
    const Eigen::Matrix3d RdAhead =
        rotationZYX(Eigen::Vector3d(ahead.phi, ahead.theta, psi + kEps * dpsi + 0.5 * kEps * kEps * d2psi));
    const Eigen::Matrix3d RdBehind =
        rotationZYX(Eigen::Vector3d(behind.phi, behind.theta, psi - kEps * dpsi + 0.5 * kEps * kEps * d2psi));
    const Eigen::Vector3d wAhead = vee(Rd.transpose() * RdAhead) / kEps;
    const Eigen::Vector3d wBehind = vee(RdBehind.transpose() * Rd) / kEps;
    const Eigen::Vector3d wd = 0.5 * (wAhead + wBehind), dwd = (wAhead - wBehind) / kEps;

    // Attitude law on SO(3) with the PD gains of eq. (23) per body axis: the errors' x, y parts are
    // the thrust axis's, z the heading's, so the allocation can give way on yaw first.
    const Eigen::Matrix3d R = rotationZYX(e);
    const Eigen::Matrix3d RtRd = R.transpose() * Rd;
    const Eigen::Vector3d eR = vee(Rd.transpose() * R);  // rotation from desired to actual, small: the angle vector
    const Eigen::Vector3d eW = w - RtRd * wd;
    const Eigen::Vector3d angularAccelCmd =
        -gains_.kpAttitude.cwiseProduct(eR) - gains_.kdAttitude.cwiseProduct(eW) - w.cross(RtRd * wd) + RtRd * dwd;
    const Eigen::Vector3d Jw = inertia_kgm2_.cwiseProduct(w);
    out.demanded.tail<3>() = inertia_kgm2_.cwiseProduct(angularAccelCmd) + w.cross(Jw);
    return out;
}

ControlOutput PdTrackingController::updateSmallAngle(const FlatOutputSample& ref, const Measurement& meas) const {
    const double g = gravity_mps2_;
    ControlOutput out;

    // eq. (21): altitude
    const double ez = ref.q[2] - meas.position_m.z(), dez = ref.dq[2] - meas.velocity_mps.z();
    out.demanded[0] = mass_kg_ * (g + ref.d2q[2] + gains_.kdZ * dez + gains_.kpZ * ez);

    // Acceleration and jerk the measured attitude produces by the linear model (19), yaw held
    // constant as eq. (26) assumes; they close the loops of eq. (28).
    const Eigen::Vector3d& e = meas.euler_rad;
    const EulerTrig c(e);
    const double cpsi = c.cpsi, spsi = c.spsi;
    const Eigen::Vector3d& w = meas.rates_radps;
    const double tth = c.sth / c.cth;
    const Eigen::Vector3d eulerDot(w[0] + c.sphi * tth * w[1] + c.cphi * tth * w[2], c.cphi * w[1] - c.sphi * w[2],
                                   (c.sphi * w[1] + c.cphi * w[2]) / c.cth);  // eqs. (5)-(6)
    Eigen::Matrix2d Rz;
    Rz << cpsi, -spsi, spsi, cpsi;
    const Eigen::Vector2d accel = g * Rz * Eigen::Vector2d(e[1], -e[0]);               // eq. (19)
    const Eigen::Vector2d jerk = g * Rz * Eigen::Vector2d(eulerDot[1], -eulerDot[0]);  // d/dt of (19)

    const Eigen::Vector2d exy = ref.q.head<2>() - meas.position_m.head<2>();
    const Eigen::Vector2d dexy = ref.dq.head<2>() - meas.velocity_mps.head<2>();
    const Eigen::Vector2d d2exy = ref.d2q.head<2>() - accel;
    const Eigen::Vector2d d3exy = ref.d3q.head<2>() - jerk;
    const Eigen::Vector2d accelCmd = ref.d2q.head<2>() + gains_.kdXY * dexy + gains_.kpXY * exy;    // eq. (25)
    const Eigen::Vector2d jerkCmd = ref.d3q.head<2>() + gains_.kdXY * d2exy + gains_.kpXY * dexy;   // eq. (28)
    const Eigen::Vector2d snapCmd = ref.d4q.head<2>() + gains_.kdXY * d3exy + gains_.kpXY * d2exy;  // eq. (28)

    // eqs. (26)-(27): flat mapping to roll/pitch references and their derivatives.
    const double psiRef = ref.q[3];
    Eigen::Matrix2d M;
    M << std::sin(psiRef), -std::cos(psiRef), std::cos(psiRef), std::sin(psiRef);
    M /= g;
    const Eigen::Vector2d att = M * accelCmd, dAtt = M * jerkCmd, d2Att = M * snapCmd;

    out.eulerRef_rad = {att[0], att[1], psiRef};
    const Eigen::Vector3d dEulerRef(dAtt[0], dAtt[1], ref.dq[3]);
    const Eigen::Vector3d d2EulerRef(d2Att[0], d2Att[1], ref.d2q[3]);
    Eigen::Vector3d eAtt = out.eulerRef_rad - e;
    eAtt[2] = wrapAngle(eAtt[2]);
    const Eigen::Vector3d deAtt = dEulerRef - eulerDot;
    // eq. (23): attitude
    out.demanded.tail<3>() = inertia_kgm2_.cwiseProduct(d2EulerRef + gains_.kdAttitude.cwiseProduct(deAtt) +
                                                        gains_.kpAttitude.cwiseProduct(eAtt));
    return out;
}

const char* allocationMethodName(AllocationMethod m) { return m == AllocationMethod::PseudoInverse ? "pinv" : "bvls"; }

Allocator::Allocator(const ActuationMatrix& A, const RotorVector& omegaMax_radps, AllocationMethod method)
    : A_(A), upper_(omegaMax_radps.cwiseAbs2()), method_(method) {
    result_.speedSquared = RotorVector::Zero(A.cols());
    result_.saturated.setConstant(A.cols(), false);
}

const Allocator::Result& Allocator::allocate(const Wrench& demanded, const RotorVector& thetaHat,
                                             const RotorVector* offset) {
    return method_ == AllocationMethod::PseudoInverse ? pseudoInverse(demanded, thetaHat, offset)
                                                      : boundedLeastSquares(demanded, thetaHat, offset);
}

namespace {

using Matrix4m = Eigen::Matrix<double, 4, Eigen::Dynamic, 0, 4, kMaxRotors>;

// y = (B B^T)^{-1} v, falling back to the minimum-norm solution when B is rank-deficient (the
// estimate says a whole axis is lost).
Eigen::Vector4d solveGram(const Matrix4m& B, const Eigen::Vector4d& v) {
    const Eigen::Matrix4d BBt = B.lazyProduct(B.transpose());
    const Eigen::LLT<Eigen::Matrix4d> llt(BBt);
    const double scale = BBt.diagonal().maxCoeff();
    if (llt.info() == Eigen::Success && llt.matrixLLT().diagonal().cwiseAbs2().minCoeff() > 1e-14 * scale)
        return llt.solve(v);
    return Eigen::JacobiSVD<Eigen::Matrix4d>(BBt, Eigen::ComputeFullU | Eigen::ComputeFullV)
        .setThreshold(1e-12)
        .solve(v);
}

}  // namespace

RotorVector Allocator::nullSpaceComponent(const RotorVector& d, const RotorVector& thetaHat) const {
    const Matrix4m B = A_ * thetaHat.asDiagonal();
    return d - B.transpose() * solveGram(B, B * d);
}

const Allocator::Result& Allocator::pseudoInverse(const Wrench& demanded, const RotorVector& thetaHat,
                                                  const RotorVector* offset) {
    // eq. (42): Omega_s = B^+ u, B^+ = B^T (B B^T)^{-1}, B = A diag(theta_hat); clipped to [0, omega_max^2].
    const Matrix4m B = A_ * thetaHat.asDiagonal();
    // With a dither d: Omega_s = d + B^+ (u - B d), i.e. B^+ u plus d's null-space part, one solve.
    RotorVector raw =
        offset ? RotorVector(*offset + B.transpose().lazyProduct(solveGram(B, demanded - B.lazyProduct(*offset))))
               : RotorVector(B.transpose().lazyProduct(solveGram(B, demanded)));
    if (yawLowPriority_ && demanded[3] != 0) {
        // Outside the limits: keep as much of the yaw torque as fits, raw = raw0 + s dz, s in [0, 1]
        // (raw0 without yaw torque, dz = B^+ [0, 0, 0, tau_z]); s = 0 when raw0 does not fit either.
        const auto outside = [&](const RotorVector& v) {
            for (Eigen::Index i = 0; i < v.size(); ++i)
                if (thetaHat[i] > kAliveCapacity && (v[i] < 0 || v[i] > upper_[i])) return true;
            return false;
        };
        if (outside(raw)) {
            const RotorVector dz = B.transpose().lazyProduct(solveGram(B, Wrench(0, 0, 0, demanded[3])));
            const RotorVector raw0 = raw - dz;
            double scale = 0;
            if (!outside(raw0)) {
                scale = 1;
                for (Eigen::Index i = 0; i < raw.size(); ++i) {
                    if (thetaHat[i] <= kAliveCapacity || dz[i] == 0) continue;
                    const double limit = dz[i] > 0 ? upper_[i] : 0.0;
                    scale = std::min(scale, (limit - raw0[i]) / dz[i]);
                }
                scale = std::clamp(scale, 0.0, 1.0);
            }
            raw = raw0 + scale * dz;
        }
    }
    for (Eigen::Index i = 0; i < raw.size(); ++i) {
        // A rotor believed dead (only the excitation dither reaches it) is not counted as saturated.
        result_.saturated[i] = thetaHat[i] > kAliveCapacity && (raw[i] < 0 || raw[i] > upper_[i]);
        result_.speedSquared[i] = std::clamp(raw[i], 0.0, upper_[i]);
    }
    return result_;
}

const Allocator::Result& Allocator::boundedLeastSquares(const Wrench& demanded, const RotorVector& thetaHat,
                                                        const RotorVector* offset) {
    // The exact minimiser of eq. (31) for B = A diag(theta_hat), which respects the limits exactly.
    // Solved in z = Omega_s / omega_max^2 with a vanishing Tikhonov term mu |z|^2 (mu = 1e-10, far
    // below the wrench residuals that matter): it picks the minimum-norm allocation among the
    // equivalent exact ones, where the plain active-set solution would leave at most four rotors
    // off their limits.
    const int m = static_cast<int>(A_.cols());
    constexpr double kMu = 1e-10;
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(4 + m, m);
    M.topRows(4) = A_ * (thetaHat.cwiseProduct(upper_)).asDiagonal();
    M.bottomRows(m).diagonal().setConstant(std::sqrt(kMu));
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(4 + m);
    rhs.head(4) = demanded;
    if (yawLowPriority_) {  // a yaw residual costs 1 % of the same residual elsewhere
        M.row(3) *= 0.1;
        rhs[3] *= 0.1;
    }
    const Eigen::VectorXd lo = Eigen::VectorXd::Zero(m), hi = Eigen::VectorXd::Ones(m);
    const BvlsResult r = solveBoundedLeastSquares(M, rhs, lo, hi, {}, warmStart_.size() == m ? &warmStart_ : nullptr);
    warmStart_ = r.x;
    const RotorVector nullDither = offset ? nullSpaceComponent(*offset, thetaHat) : RotorVector::Zero(m);
    for (int i = 0; i < m; ++i) {
        double x = r.x[i] * upper_[i];
        if (offset) x += nullDither[i];
        result_.saturated[i] = thetaHat[i] > kAliveCapacity && (x <= 0 || x >= upper_[i]);
        result_.speedSquared[i] = std::clamp(x, 0.0, upper_[i]);
    }
    return result_;
}

}  // namespace mavrisk::sim
