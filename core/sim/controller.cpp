#include "core/sim/controller.h"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace mavrisk::sim {

namespace {

double wrapAngle(double a) { return std::remainder(a, 2 * std::numbers::pi); }

}  // namespace

const char* attitudeReferenceName(AttitudeReference a) {
    return a == AttitudeReference::SmallAngle ? "small-angle" : "exact";
}

const char* attitudeErrorLawName(AttitudeErrorLaw l) {
    return l == AttitudeErrorLaw::TiltPrioritised ? "tilt-prioritised" : "geometric";
}

namespace {

Eigen::Vector3d veeOfAntisymmetricPart(const Eigen::Matrix3d& M) {
    return {0.5 * (M(2, 1) - M(1, 2)), 0.5 * (M(0, 2) - M(2, 0)), 0.5 * (M(1, 0) - M(0, 1))};
}

}  // namespace

Eigen::Vector3d geometricAttitudeError(const Eigen::Matrix3d& R, const Eigen::Matrix3d& Rd) {
    return veeOfAntisymmetricPart(Rd.transpose() * R);
}

AttitudeError tiltPrioritisedAttitudeError(const Eigen::Matrix3d& R, const Eigen::Matrix3d& Rd) {
    AttitudeError out;
    const Eigen::Vector3d b3 = R.col(2), b3d = Rd.col(2);
    const Eigen::Vector3d axis = b3d.cross(b3);  // world frame, from the desired axis to the actual
    const double s = axis.norm(), c = b3d.dot(b3);
    out.tilt_rad = std::atan2(s, c);
    Eigen::Vector3d unitAxis;
    if (s > 1e-12)
        unitAxis = axis / s;
    else if (c > 0)
        unitAxis = Eigen::Vector3d::UnitX();  // aligned: no tilt, any axis
    else
        unitAxis = R.col(0);  // upside down: tilt pi about the body x axis
    // In the body frame the axis has no z part (it is normal to b3).
    const Eigen::Vector3d tiltBody = out.tilt_rad * (R.transpose() * unitAxis);
    // Undo the tilt: Rt R has the desired thrust axis; Rd^T Rt R is then a rotation about z.
    const Eigen::Matrix3d Rt = Eigen::AngleAxisd(-out.tilt_rad, unitAxis).toRotationMatrix();
    const Eigen::Matrix3d M = Rd.transpose() * Rt * R;
    out.yaw_rad = std::atan2(M(1, 0) - M(0, 1), M(0, 0) + M(1, 1));
    out.vector = {tiltBody.x(), tiltBody.y(), out.yaw_rad};
    return out;
}

PdTrackingController::PdTrackingController(const Airframe& airframe, const PdGains& gains, AttitudeReference mode,
                                           AttitudeErrorLaw errorLaw)
    : gains_(gains),
      mode_(mode),
      errorLaw_(errorLaw),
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
    const auto vee = veeOfAntisymmetricPart;
    const Eigen::Matrix3d Rd = rotationZYX(out.eulerRef_rad);
    const Eigen::Matrix3d RdAhead =
        rotationZYX(Eigen::Vector3d(ahead.phi, ahead.theta, psi + kEps * dpsi + 0.5 * kEps * kEps * d2psi));
    const Eigen::Matrix3d RdBehind =
        rotationZYX(Eigen::Vector3d(behind.phi, behind.theta, psi - kEps * dpsi + 0.5 * kEps * kEps * d2psi));
    const Eigen::Vector3d wAhead = vee(Rd.transpose() * RdAhead) / kEps;
    const Eigen::Vector3d wBehind = vee(RdBehind.transpose() * Rd) / kEps;
    const Eigen::Vector3d wd = 0.5 * (wAhead + wBehind), dwd = (wAhead - wBehind) / kEps;

    // Attitude law on SO(3) with the PD gains of eq. (23) per body axis; with the tilt-prioritised
    // error its x, y parts are the thrust axis's whatever the yaw error, z the heading's.
    const Eigen::Matrix3d R = rotationZYX(e);
    const Eigen::Matrix3d RtRd = R.transpose() * Rd;
    const Eigen::Vector3d eR = errorLaw_ == AttitudeErrorLaw::TiltPrioritised
                                   ? tiltPrioritisedAttitudeError(R, Rd).vector
                                   : geometricAttitudeError(R, Rd);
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

}  // namespace mavrisk::sim
