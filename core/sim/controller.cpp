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

PdTrackingController::PdTrackingController(const Airframe& airframe, const PdGains& gains)
    : gains_(gains),
      mass_kg_(airframe.mass_kg),
      gravity_mps2_(airframe.gravity_mps2),
      inertia_kgm2_(airframe.inertia_kgm2) {}

ControlOutput PdTrackingController::update(const FlatOutputSample& ref, const Measurement& meas) const {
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
