#include "core/sim/plant.h"

#include <cmath>

namespace mavrisk::sim {

namespace {

// eq. (4)
Eigen::Matrix3d rotationFromTrig(const EulerTrig& c) {
    Eigen::Matrix3d R;
    R << c.cpsi * c.cth, c.cpsi * c.sth * c.sphi - c.spsi * c.cphi, c.cpsi * c.sth * c.cphi + c.spsi * c.sphi,  //
        c.spsi * c.cth, c.spsi * c.sth * c.sphi + c.cpsi * c.cphi, c.spsi * c.sth * c.cphi - c.cpsi * c.sphi,   //
        -c.sth, c.cth * c.sphi, c.cth * c.cphi;
    return R;
}

// eqs. (5)-(6)
Eigen::Vector3d eulerRatesFromTrig(const EulerTrig& c, const Eigen::Vector3d& w) {
    const double tth = c.sth / c.cth;
    return {w[0] + c.sphi * tth * w[1] + c.cphi * tth * w[2], c.cphi * w[1] - c.sphi * w[2],
            (c.sphi * w[1] + c.cphi * w[2]) / c.cth};
}

}  // namespace

Eigen::Matrix3d rotationZYX(const Eigen::Vector3d& euler_rad) { return rotationFromTrig(EulerTrig(euler_rad)); }

Eigen::Vector3d eulerRates(const Eigen::Vector3d& euler_rad, const Eigen::Vector3d& rates_radps) {
    return eulerRatesFromTrig(EulerTrig(euler_rad), rates_radps);
}

Eigen::Matrix3d skew(const Eigen::Vector3d& w) {  // eq. (8)
    Eigen::Matrix3d S;
    S << 0, -w[2], w[1], w[2], 0, -w[0], -w[1], w[0], 0;
    return S;
}

Eigen::Vector3d PlantState::worldVelocity() const { return rotationZYX(euler_rad) * velocity_mps; }  // eq. (3)

Plant::Plant(const Airframe& airframe, double motorTimeConstant_s, bool rotorAccelerationTorque)
    : m_(airframe.rotorCount()),
      A_(actuationMatrix(airframe)),
      mass_kg_(airframe.mass_kg),
      gravity_mps2_(airframe.gravity_mps2),
      rotorInertia_kgm2_(airframe.rotorInertia_kgm2),
      motorTimeConstant_s_(motorTimeConstant_s),
      accelerationTorque_(rotorAccelerationTorque),
      inertia_kgm2_(airframe.inertia_kgm2),
      aero_(airframe.aerodynamics) {
    theta_.resize(m_);
    rotorPositions_.resize(3, m_);
    stopped_ = RotorVector::Zero(m_);
    omegaMax_.resize(m_);
    spinMomentumSign_.resize(m_);
    rotorAxes_.resize(3, m_);
    thrustVectors_.resize(3, m_);
    for (int i = 0; i < m_; ++i) {
        const Rotor& r = airframe.rotors[i];
        theta_[i] = r.capacity;
        omegaMax_[i] = r.omegaMax_radps;
        // A CW rotor (seen from above) spins about -axis: momentum -I Omega a; CCW: +I Omega a.
        spinMomentumSign_[i] = -yawSign(r.spin);
        rotorAxes_.col(i) = r.axis.normalized();
        rotorPositions_.col(i) = r.position_m;
        thrustVectors_.col(i) = r.effectiveThrustCoefficient() * rotorAxes_.col(i);
        allAxesUp_ = allAxesUp_ && (rotorAxes_.col(i) - Eigen::Vector3d::UnitZ()).norm() == 0;
    }
}

void Plant::setAerodynamics(double airDensity_kgpm3, double groundHeight_m) {
    aerodynamics_ = true;
    airDensity_kgpm3_ = airDensity_kgpm3;
    groundHeight_m_ = groundHeight_m;
}

AerodynamicWrench Plant::aerodynamicWrench(const PlantState& s, const Eigen::Matrix3d& R) const {
    AerodynamicWrench out;
    if (!aerodynamics_) return out;
    out.airVelocity_mps = s.velocity_mps - R.transpose() * wind_;
    out.force_N =
        bodyDragForce(out.airVelocity_mps, aero_.bodyDragCoefficient, aero_.referenceArea_m2, airDensity_kgpm3_);
    const bool rotorDrag = aero_.rotorDragCoefficient > 0 || aero_.rollingMomentCoefficient > 0;
    const bool groundEffect = aero_.rotorRadius_m > 0;
    if (!rotorDrag && !groundEffect) return out;
    for (int i = 0; i < m_; ++i) {
        const Eigen::Vector3d r = rotorPositions_.col(i), a = rotorAxes_.col(i);
        const double omega = s.rotorSpeed_radps[i];
        Eigen::Vector3d force = Eigen::Vector3d::Zero();
        if (rotorDrag) {
            const Eigen::Vector3d hub = out.airVelocity_mps + s.rates_radps.cross(r);
            const Eigen::Vector3d inPlane = hub - hub.dot(a) * a;
            const double scale = omega * theta_[i];  // a damaged propeller drags as it thrusts
            force = -scale * aero_.rotorDragCoefficient * inPlane;
            out.moment_Nm -= scale * aero_.rollingMomentCoefficient * inPlane;
        }
        if (groundEffect) {
            const double height = s.position_m.z() + R.row(2).dot(r) - groundHeight_m_;
            const double extra = groundEffectRatio(height, aero_.rotorRadius_m) - 1.0;
            if (extra > 0) force += extra * theta_[i] * omega * omega * thrustVectors_.col(i);
        }
        out.force_N += force;
        out.moment_Nm += r.cross(force);
    }
    return out;
}

Wrench Plant::wrench(const RotorVector& rotorSpeed_radps) const {
    const RotorVector effective = theta_.cwiseProduct(rotorSpeed_radps.cwiseAbs2());
    return A_ * effective;  // eq. (41)
}

Eigen::Vector3d Plant::rotorMomentum(const RotorVector& rotorSpeed_radps) const {
    if (allAxesUp_) return {0, 0, rotorInertia_kgm2_ * spinMomentumSign_.dot(rotorSpeed_radps)};
    return rotorInertia_kgm2_ * (rotorAxes_ * spinMomentumSign_.cwiseProduct(rotorSpeed_radps));
}

Eigen::Vector3d Plant::angularMomentum(const PlantState& s) const {
    return inertia_kgm2_.cwiseProduct(s.rates_radps) + rotorMomentum(s.rotorSpeed_radps);
}

const EulerTrig& Plant::trig(const Eigen::Vector3d& e) const {
    if (e != cachedEuler_) {
        cachedTrig_ = EulerTrig(e);
        cachedEuler_ = e;
    }
    return cachedTrig_;
}

Eigen::Matrix3d Plant::rotation(const Eigen::Vector3d& euler_rad) const { return rotationFromTrig(trig(euler_rad)); }

Plant::Derivative Plant::derivative(const PlantState& s, const RotorVector& speedRef) const {
    const EulerTrig& c = trig(s.euler_rad);
    const Eigen::Matrix3d R = rotationFromTrig(c);
    const RotorVector effective = theta_.cwiseProduct(s.rotorSpeed_radps.cwiseAbs2());
    const Wrench u = A_.lazyProduct(effective);
    // Body force: for rotors along body z this is [0, 0, T] of eq. (7); tilted axes add their
    // in-plane components.
    Eigen::Vector3d force = allAxesUp_ ? Eigen::Vector3d(0, 0, u[0]) : Eigen::Vector3d(thrustVectors_ * effective);
    Eigen::Vector3d aeroMoment = Eigen::Vector3d::Zero();
    if (aerodynamics_) {
        const AerodynamicWrench aero = aerodynamicWrench(s, R);
        force += aero.force_N;
        aeroMoment = aero.moment_Nm;
    }
    const Eigen::Vector3d& w = s.rates_radps;
    const Eigen::Vector3d Jw = inertia_kgm2_.cwiseProduct(w);

    Derivative d;
    d.dPosition = R * s.velocity_mps;     // eq. (3)
    d.dEuler = eulerRatesFromTrig(c, w);  // eqs. (5)-(6)
    d.dVelocity = force / mass_kg_ + gravity_mps2_ * Eigen::Vector3d(c.sth, -c.sphi * c.cth, -c.cphi * c.cth) -
                  w.cross(s.velocity_mps);  // eq. (7)
    if (motorTimeConstant_s_ > 0)
        d.dRotor = (speedRef - s.rotorSpeed_radps) / motorTimeConstant_s_;  // first-order motor
    else
        d.dRotor = RotorVector::Zero(m_);
    // eq. (9) with the rotors' gyroscopic term and the reaction torque of their acceleration:
    // d/dt (J P + h) + P x (J P + h) = tau, i.e. J dP = tau - P x (J P + h) - dh/dt.
    Eigen::Vector3d torque = u.tail<3>() - w.cross(Jw + rotorMomentum(s.rotorSpeed_radps));
    if (accelerationTorque_ && motorTimeConstant_s_ > 0) torque -= rotorMomentum(d.dRotor);
    if (aerodynamics_) torque += aeroMoment;
    d.dRates = torque.cwiseQuotient(inertia_kgm2_);
    return d;
}

void Plant::step(PlantState& state, const RotorVector& speedRef_radps, double h) const {
    const RotorVector ref =
        speedRef_radps.cwiseMax(0.0).cwiseMin(omegaMax_).cwiseProduct(RotorVector::Ones(m_) - stopped_);
    if (motorTimeConstant_s_ <= 0) {
        // Ideal motors jump to the reference: the reaction is the impulse -Delta h on the body.
        if (accelerationTorque_)
            state.rates_radps -= rotorMomentum(ref - state.rotorSpeed_radps).cwiseQuotient(inertia_kgm2_);
        state.rotorSpeed_radps = ref;
    }

    auto advance = [&](const PlantState& base, const Derivative& d, double dt) {
        PlantState s = base;
        s.position_m += dt * d.dPosition;
        s.euler_rad += dt * d.dEuler;
        s.velocity_mps += dt * d.dVelocity;
        s.rates_radps += dt * d.dRates;
        s.rotorSpeed_radps += dt * d.dRotor;
        return s;
    };
    const Derivative k1 = derivative(state, ref);
    const Derivative k2 = derivative(advance(state, k1, 0.5 * h), ref);
    const Derivative k3 = derivative(advance(state, k2, 0.5 * h), ref);
    const Derivative k4 = derivative(advance(state, k3, h), ref);
    const double w = h / 6.0;
    state.position_m += w * (k1.dPosition + 2 * k2.dPosition + 2 * k3.dPosition + k4.dPosition);
    state.euler_rad += w * (k1.dEuler + 2 * k2.dEuler + 2 * k3.dEuler + k4.dEuler);
    state.velocity_mps += w * (k1.dVelocity + 2 * k2.dVelocity + 2 * k3.dVelocity + k4.dVelocity);
    state.rates_radps += w * (k1.dRates + 2 * k2.dRates + 2 * k3.dRates + k4.dRates);
    state.rotorSpeed_radps += w * (k1.dRotor + 2 * k2.dRotor + 2 * k3.dRotor + k4.dRotor);
    // The exact motor solution stays in [0, omega_max]; keep RK4's rounding there too.
    state.rotorSpeed_radps = state.rotorSpeed_radps.cwiseMax(0.0).cwiseMin(omegaMax_);
}

}  // namespace mavrisk::sim
