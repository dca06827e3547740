#include "core/planning/flat_map.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "core/base/errors.h"

namespace mavrisk::planning {

Eigen::Matrix4d flatWrenchMatrix(const Airframe& airframe, double psi) {
    const double m = airframe.mass_kg, g = airframe.gravity_mps2;
    const Eigen::Vector3d J = airframe.inertia_kgm2;
    const double s = std::sin(psi), c = std::cos(psi);
    Eigen::Matrix4d M = Eigen::Matrix4d::Zero();  // columns: z'', x'''', y'''', psi''
    M(0, 0) = m;                                  // eq. (20): T = m (g + z'')
    // eq. (26) differentiated twice at constant psi_ref: [phi'', theta''] = R(psi) [x'''', y''''] / g;
    // eq. (22): tau = J [phi'', theta'', psi''].
    M(1, 1) = J[0] * s / g;
    M(1, 2) = -J[0] * c / g;
    M(2, 1) = J[1] * c / g;
    M(2, 2) = J[1] * s / g;
    M(3, 3) = J[2];
    return M;
}

Eigen::Vector4d flatWrench(const Airframe& airframe, const FlatOutputSample& s, double psiRef) {
    const Eigen::Vector4d features(s.d2q[2], s.d4q[0], s.d4q[1], s.d2q[3]);
    return Eigen::Vector4d(airframe.hoverThrust_N(), 0, 0, 0) + flatWrenchMatrix(airframe, psiRef) * features;
}

// ---------------------------------------------------------------------------------------------
// Exact map. Scalars are either double or Dual (value + gradient over the 12 features); time
// functions are second-order jets (value, first and second time derivative).

namespace {

// Value and gradient over N inputs (the 12 features; with the air also the velocity).
template <int N>
struct DualN {
    using Grad = Eigen::Matrix<double, N, 1>;
    double v = 0;
    Grad g = Grad::Zero();
    DualN() = default;
    DualN(double value) : v(value) {}  // NOLINT: constants convert implicitly
    DualN(double value, int seed) : v(value) { g[seed] = 1; }
};
template <int N>
DualN<N> operator+(const DualN<N>& a, const DualN<N>& b) {
    DualN<N> r;
    r.v = a.v + b.v;
    r.g = a.g + b.g;
    return r;
}
template <int N>
DualN<N> operator-(const DualN<N>& a, const DualN<N>& b) {
    DualN<N> r;
    r.v = a.v - b.v;
    r.g = a.g - b.g;
    return r;
}
template <int N>
DualN<N> operator-(const DualN<N>& a) {
    DualN<N> r;
    r.v = -a.v;
    r.g = -a.g;
    return r;
}
template <int N>
DualN<N> operator*(const DualN<N>& a, const DualN<N>& b) {
    DualN<N> r;
    r.v = a.v * b.v;
    r.g = b.v * a.g + a.v * b.g;
    return r;
}
template <int N>
DualN<N> operator/(const DualN<N>& a, const DualN<N>& b) {
    DualN<N> r;
    r.v = a.v / b.v;
    r.g = (a.g - r.v * b.g) / b.v;
    return r;
}
template <int N>
DualN<N> chain(double value, double derivative, const DualN<N>& x) {
    DualN<N> r;
    r.v = value;
    r.g = derivative * x.g;
    return r;
}
template <int N>
DualN<N> sin(const DualN<N>& x) {
    return chain(std::sin(x.v), std::cos(x.v), x);
}
template <int N>
DualN<N> cos(const DualN<N>& x) {
    return chain(std::cos(x.v), -std::sin(x.v), x);
}
template <int N>
DualN<N> sqrt(const DualN<N>& x) {
    const double s = std::sqrt(x.v);
    return chain(s, 0.5 / s, x);
}
template <int N>
DualN<N> abs(const DualN<N>& x) {
    return chain(std::abs(x.v), x.v < 0 ? -1.0 : 1.0, x);
}
template <int N>
DualN<N> atan2(const DualN<N>& y, const DualN<N>& x) {
    DualN<N> r;
    r.v = std::atan2(y.v, x.v);
    const double r2 = x.v * x.v + y.v * y.v;
    r.g = (x.v * y.g - y.v * x.g) / r2;
    return r;
}
using Dual = DualN<kExactFeatureCount>;
constexpr int kAirInputCount = kExactFeatureCount + 3;  // the features and the velocity
using AirDual = DualN<kAirInputCount>;
using TiltDual = DualN<3>;  // over the unknowns (phi, theta, T) of the force balance
template <int N>
double value(const DualN<N>& x) {
    return x.v;
}
double value(double x) { return x; }
using std::abs;
using std::atan2;
using std::cos;
using std::sin;
using std::sqrt;

// Second-order Taylor jet in time: x, x', x''.
template <class S>
struct Jet {
    S v, d, dd;
};
template <class S>
Jet<S> operator+(const Jet<S>& a, const Jet<S>& b) {
    return {a.v + b.v, a.d + b.d, a.dd + b.dd};
}
template <class S>
Jet<S> operator-(const Jet<S>& a, const Jet<S>& b) {
    return {a.v - b.v, a.d - b.d, a.dd - b.dd};
}
template <class S>
Jet<S> operator-(const Jet<S>& a) {
    return {-a.v, -a.d, -a.dd};
}
template <class S>
Jet<S> operator*(const Jet<S>& a, const Jet<S>& b) {
    return {a.v * b.v, a.d * b.v + a.v * b.d, a.dd * b.v + S(2.0) * a.d * b.d + a.v * b.dd};
}
template <class S>
Jet<S> jsin(const Jet<S>& x) {
    const S s = sin(x.v), c = cos(x.v);
    return {s, c * x.d, c * x.dd - s * x.d * x.d};
}
template <class S>
Jet<S> jcos(const Jet<S>& x) {
    const S s = sin(x.v), c = cos(x.v);
    return {c, -s * x.d, -s * x.dd - c * x.d * x.d};
}
template <class S>
Jet<S> jsqrt(const Jet<S>& x) {
    const S v = sqrt(x.v);
    const S d = x.d / (S(2.0) * v);
    return {v, d, (x.dd - S(2.0) * d * d) / (S(2.0) * v)};
}
template <class S>
Jet<S> jatan2(const Jet<S>& y, const Jet<S>& x) {
    const S r2 = x.v * x.v + y.v * y.v;
    const S n = x.v * y.d - y.v * x.d;     // numerator of the first derivative
    const S dn = x.v * y.dd - y.v * x.dd;  // its derivative (the x' y' terms cancel)
    const S dr2 = S(2.0) * (x.v * x.d + y.v * y.d);
    return {atan2(y.v, x.v), n / r2, (dn * r2 - n * dr2) / (r2 * r2)};
}

template <class S>
struct ExactResult {
    S T, tau[3];
    double euler[3], eulerRate[3], omega[3], omegaDot[3];
};

// Body rates from the attitude's jets, omega = W [phi', theta', psi'] (inverse of eqs. 5-6), and
// eq. (9) without the rotors' term solved for the torque, tau = J omega' + omega x J omega. The rate
// jets are of one order less (their .dd slot is not needed and left zero).
template <class S>
void rigidBodyTorque(const Eigen::Vector3d& J, const Jet<S>& phi, const Jet<S>& theta, const Jet<S>& psi,
                     ExactResult<S>& r, S (&omega)[3]) {
    const Jet<S> sph = jsin(phi), cph = jcos(phi), sth = jsin(theta), cth = jcos(theta);
    const Jet<S> dphi{phi.d, phi.dd, S(0.0)}, dth{theta.d, theta.dd, S(0.0)}, dpsi{psi.d, psi.dd, S(0.0)};
    const Jet<S> w0 = dphi - sth * dpsi;
    const Jet<S> w1 = cph * dth + sph * cth * dpsi;
    const Jet<S> w2 = cph * cth * dpsi - sph * dth;
    const S w[3] = {w0.v, w1.v, w2.v}, dw[3] = {w0.d, w1.d, w2.d};
    const S Jw[3] = {S(J[0]) * w[0], S(J[1]) * w[1], S(J[2]) * w[2]};
    r.tau[0] = S(J[0]) * dw[0] + (w[1] * Jw[2] - w[2] * Jw[1]);
    r.tau[1] = S(J[1]) * dw[1] + (w[2] * Jw[0] - w[0] * Jw[2]);
    r.tau[2] = S(J[2]) * dw[2] + (w[0] * Jw[1] - w[1] * Jw[0]);
    const Jet<S>* e[3] = {&phi, &theta, &psi};
    for (int i = 0; i < 3; ++i) {
        omega[i] = w[i];
        r.euler[i] = value(e[i]->v);
        r.eulerRate[i] = value(e[i]->d);
        r.omega[i] = value(w[i]);
        r.omegaDot[i] = value(dw[i]);
    }
}

template <class S>
ExactResult<S> exactMap(const Airframe& airframe, const S (&f)[kExactFeatureCount]) {
    const double m = airframe.mass_kg, g = airframe.gravity_mps2;
    // Specific force f = a + g e_z and its time derivatives (jerk, snap).
    const Jet<S> fx{f[0], f[3], f[6]}, fy{f[1], f[4], f[7]}, fz{f[2] + S(g), f[5], f[8]};
    const Jet<S> psi{f[9], f[10], f[11]};
    const Jet<S> c = jcos(psi), s = jsin(psi);
    const Jet<S> fxp = c * fx + s * fy, fyp = c * fy - s * fx;  // Rz(-psi) f
    const Jet<S> theta = jatan2(fxp, fz);
    const Jet<S> phi = jatan2(-fyp, jsqrt(fxp * fxp + fz * fz));
    ExactResult<S> r;
    // eq. (7) along the body z axis: T = m |a + g e_z|.
    r.T = S(m) * sqrt(fx.v * fx.v + fy.v * fy.v + fz.v * fz.v);
    S omega[3];
    rigidBodyTorque(airframe.inertia_kgm2, phi, theta, psi, r, omega);
    return r;
}

// ---------------------------------------------------------------------------------------------
// The map in the air (flat_map.h): the force balance solved for (phi, theta, T).

template <class S>
Jet<S> operator*(double c, const Jet<S>& a) {
    const S k(c);
    return {k * a.v, k * a.d, k * a.dd};
}
template <class S>
Jet<S> jconst(double c) {
    return {S(c), S(0.0), S(0.0)};
}
// x |x|: continuously differentiable, its second derivative jumps at 0.
template <class S>
Jet<S> jsignedSquare(const Jet<S>& x) {
    const S ax = abs(x.v);
    const S sign(value(x.v) < 0 ? -1.0 : 1.0);
    return {ax * x.v, S(2.0) * ax * x.d, S(2.0) * (sign * x.d * x.d + ax * x.dd)};
}

// The airframe's aerodynamic constants in the planner's air.
struct AirConstants {
    Eigen::Vector3d bodyDrag = Eigen::Vector3d::Zero();      // 0.5 rho Cd_i A_i [N s^2/m^2]
    Eigen::Matrix3d rotorInPlane = Eigen::Matrix3d::Zero();  // sum_i theta_i (I - a_i a_i')
    double rotorDrag = 0, rollingMoment = 0;                 // k_drag, k_roll
    double thrustPerSquaredSpeed = 0;                        // sum_i theta_i b_i a_i,z
    Eigen::Vector3d wind = Eigen::Vector3d::Zero();
};

AirConstants airConstants(const Airframe& af, const PlannerAerodynamics& air, int wind) {
    AirConstants k;
    const AerodynamicCoefficients& c = af.aerodynamics;
    k.bodyDrag = 0.5 * air.airDensity_kgpm3 * c.bodyDragCoefficient.cwiseProduct(c.referenceArea_m2);
    k.rotorDrag = c.rotorDragCoefficient;
    k.rollingMoment = c.rollingMomentCoefficient;
    for (const Rotor& r : af.rotors) {
        const Eigen::Vector3d a = r.axis.normalized();
        k.rotorInPlane += r.capacity * (Eigen::Matrix3d::Identity() - a * a.transpose());
        k.thrustPerSquaredSpeed += r.capacity * r.effectiveThrustCoefficient() * a.z();
    }
    k.wind = air.wind(wind);
    return k;
}

template <class S>
struct BalanceInputs {
    Jet<S> force[3];     // m (a + g e_z) in {g}
    Jet<S> airspeed[3];  // v - wind in {g}
    Jet<S> cpsi, spsi;   // of the yaw
};

template <class S>
BalanceInputs<S> balanceInputs(const Airframe& af, const AirConstants& k, const S (&f)[kAirInputCount]) {
    const double m = af.mass_kg, g = af.gravity_mps2;
    BalanceInputs<S> in;
    in.force[0] = m * Jet<S>{f[0], f[3], f[6]};
    in.force[1] = m * Jet<S>{f[1], f[4], f[7]};
    in.force[2] = m * Jet<S>{f[2] + S(g), f[5], f[8]};
    for (int i = 0; i < 3; ++i) in.airspeed[i] = Jet<S>{f[12 + i] - S(k.wind[i]), f[i], f[3 + i]};
    const Jet<S> psi{f[9], f[10], f[11]};
    in.cpsi = jcos(psi);
    in.spsi = jsin(psi);
    return in;
}

// The force balance R' m (a + g e_z) - D(v_b, Omega_bar) - T e_z = 0 at x = (phi, theta, T); also
// the body airspeed v_b and the aerodynamic force D (body frame).
template <class S>
void forceBalance(const AirConstants& k, const BalanceInputs<S>& in, const Jet<S> (&x)[3], Jet<S> (&residual)[3],
                  Jet<S> (&bodyAirspeed)[3], Jet<S> (&aeroForce)[3]) {
    const Jet<S> cph = jcos(x[0]), sph = jsin(x[0]), cth = jcos(x[1]), sth = jsin(x[1]);
    // R' u = Rx(-phi) Ry(-theta) Rz(-psi) u (R = Rz(psi) Ry(theta) Rx(phi), eq. 4).
    auto toBody = [&](const Jet<S>(&u)[3], Jet<S>(&b)[3]) {
        const Jet<S> u1x = in.cpsi * u[0] + in.spsi * u[1], u1y = in.cpsi * u[1] - in.spsi * u[0];
        const Jet<S> u2z = sth * u1x + cth * u[2];
        b[0] = cth * u1x - sth * u[2];
        b[1] = cph * u1y + sph * u2z;
        b[2] = cph * u2z - sph * u1y;
    };
    Jet<S> fb[3];
    toBody(in.force, fb);
    toBody(in.airspeed, bodyAirspeed);
    const Jet<S> speedSquared = (1.0 / k.thrustPerSquaredSpeed) * x[2];
    const Jet<S> omegaBar = value(speedSquared.v) > 0 ? jsqrt(speedSquared) : jconst<S>(0.0);
    for (int i = 0; i < 3; ++i) {
        Jet<S> inPlane = jconst<S>(0.0);
        for (int j = 0; j < 3; ++j)
            if (k.rotorInPlane(i, j) != 0) inPlane = inPlane + k.rotorInPlane(i, j) * bodyAirspeed[j];
        aeroForce[i] = -(k.bodyDrag[i] * jsignedSquare(bodyAirspeed[i])) - k.rotorDrag * (omegaBar * inPlane);
        residual[i] = fb[i] - aeroForce[i];
    }
    residual[2] = residual[2] - x[2];
}

constexpr int kBalanceNewtonIterations = 60;
// Chord iterations on the jets after Newton's method has converged: each adds one order of the
// implicit function's expansion (value, time derivatives up to 2, their gradients: 3 needed).
constexpr int kBalanceChordIterations = 4;

struct BalanceSolution {
    double x[3] = {0, 0, 0};
    Eigen::Matrix3d inverseJacobian = Eigen::Matrix3d::Identity();
};

BalanceSolution solveForceBalance(const Airframe& af, const AirConstants& k, const ExactFeatures& feat,
                                  const Eigen::Vector3d& velocity) {
    TiltDual in[kAirInputCount];
    for (int i = 0; i < kExactFeatureCount; ++i) in[i] = TiltDual(feat[i]);
    for (int i = 0; i < 3; ++i) in[kExactFeatureCount + i] = TiltDual(velocity[i]);
    const BalanceInputs<TiltDual> bi = balanceInputs(af, k, in);
    // Start: the vacuum's attitude and thrust.
    const double fx = bi.force[0].v.v, fy = bi.force[1].v.v, fz = bi.force[2].v.v;
    const double c = bi.cpsi.v.v, s = bi.spsi.v.v;
    const double fxp = c * fx + s * fy, fyp = c * fy - s * fx;
    BalanceSolution sol;
    sol.x[1] = std::atan2(fxp, fz);
    sol.x[0] = std::atan2(-fyp, std::hypot(fxp, fz));
    sol.x[2] = std::sqrt(fx * fx + fy * fy + fz * fz);
    const double scale = 1 + sol.x[2];
    auto evaluate = [&](Eigen::Vector3d& r, Eigen::Matrix3d& jac) {
        Jet<TiltDual> x[3], res[3], vb[3], d[3];
        for (int i = 0; i < 3; ++i) x[i] = {TiltDual(sol.x[i], i), TiltDual(0.0), TiltDual(0.0)};
        forceBalance(k, bi, x, res, vb, d);
        for (int i = 0; i < 3; ++i) {
            r[i] = res[i].v.v;
            jac.row(i) = res[i].v.g.transpose();
        }
    };
    Eigen::Vector3d r;
    Eigen::Matrix3d jac;
    evaluate(r, jac);
    bool converged = false;
    for (int it = 0; it < kBalanceNewtonIterations && std::isfinite(r.norm()); ++it) {
        if (r.norm() <= 1e-13 * scale) {
            converged = true;
            break;
        }
        const Eigen::Vector3d step = jac.partialPivLu().solve(r);
        const double x0[3] = {sol.x[0], sol.x[1], sol.x[2]};
        const double r0 = r.norm();
        // Damped: halve the step while the residual grows.
        for (double alpha = 1; alpha >= 1.0 / 1024; alpha *= 0.5) {
            for (int i = 0; i < 3; ++i) sol.x[i] = x0[i] - alpha * step[i];
            evaluate(r, jac);
            if (r.norm() < r0) break;
        }
    }
    if (!converged && !(r.norm() <= 1e-9 * scale))
        throw SolverError(
            "exact flat wrench with drag: the force balance has no solution at this sample (the drag "
            "needs more than a tilt can give; residual " +
            std::to_string(r.norm()) + " N)");
    sol.inverseJacobian = jac.inverse();
    return sol;
}

template <class S>
ExactResult<S> exactMapInAir(const Airframe& af, const AirConstants& k, const BalanceSolution& sol,
                             const S (&f)[kAirInputCount], double (&force)[3], double (&moment)[3],
                             double& rotorSpeed) {
    const BalanceInputs<S> in = balanceInputs(af, k, f);
    Jet<S> x[3], res[3], vb[3], d[3];
    for (int i = 0; i < 3; ++i) x[i] = jconst<S>(sol.x[i]);
    for (int it = 0; it < kBalanceChordIterations; ++it) {
        forceBalance(k, in, x, res, vb, d);
        Jet<S> next[3];
        for (int i = 0; i < 3; ++i) {
            next[i] = x[i];
            for (int j = 0; j < 3; ++j) next[i] = next[i] - sol.inverseJacobian(i, j) * res[j];
        }
        for (int i = 0; i < 3; ++i) x[i] = next[i];
    }
    forceBalance(k, in, x, res, vb, d);  // the body airspeed and the drag at the solution
    const Jet<S> psi{f[9], f[10], f[11]};
    ExactResult<S> r;
    r.T = x[2].v;
    S omega[3];
    rigidBodyTorque(af.inertia_kgm2, x[0], x[1], psi, r, omega);
    // The rotors' drag moment at their hubs and their rolling moments, all at Omega_bar.
    const S speed = value(r.T) > 0 ? sqrt(r.T * S(1.0 / k.thrustPerSquaredSpeed)) : S(0.0);
    S m[3] = {S(0.0), S(0.0), S(0.0)};
    if (k.rotorDrag > 0 || k.rollingMoment > 0) {
        for (const Rotor& rotor : af.rotors) {
            const Eigen::Vector3d p = rotor.position_m, a = rotor.axis.normalized();
            const S hub[3] = {vb[0].v + (omega[1] * S(p.z()) - omega[2] * S(p.y())),
                              vb[1].v + (omega[2] * S(p.x()) - omega[0] * S(p.z())),
                              vb[2].v + (omega[0] * S(p.y()) - omega[1] * S(p.x()))};
            const S along = hub[0] * S(a.x()) + hub[1] * S(a.y()) + hub[2] * S(a.z());
            const S scale = S(rotor.capacity) * speed;
            S perp[3], drag[3];
            for (int i = 0; i < 3; ++i) {
                perp[i] = hub[i] - along * S(a[i]);
                drag[i] = -(S(k.rotorDrag) * scale * perp[i]);
            }
            m[0] = m[0] + (S(p.y()) * drag[2] - S(p.z()) * drag[1]) - S(k.rollingMoment) * scale * perp[0];
            m[1] = m[1] + (S(p.z()) * drag[0] - S(p.x()) * drag[2]) - S(k.rollingMoment) * scale * perp[1];
            m[2] = m[2] + (S(p.x()) * drag[1] - S(p.y()) * drag[0]) - S(k.rollingMoment) * scale * perp[2];
        }
    }
    // eq. (9) with the air's moment: J omega' + omega x J omega = tau + M_aero.
    for (int i = 0; i < 3; ++i) {
        r.tau[i] = r.tau[i] - m[i];
        force[i] = value(d[i].v);
        moment[i] = value(m[i]);
    }
    rotorSpeed = value(speed);
    return r;
}

}  // namespace

ExactFeatures exactFeatures(const FlatOutputSample& s) {
    ExactFeatures f;
    f << s.d2q[0], s.d2q[1], s.d2q[2], s.d3q[0], s.d3q[1], s.d3q[2], s.d4q[0], s.d4q[1], s.d4q[2], s.q[3], s.dq[3],
        s.d2q[3];
    return f;
}

ExactFlatState exactFlatState(const Airframe& airframe, const FlatOutputSample& sample, bool withJacobian) {
    const ExactFeatures feat = exactFeatures(sample);
    ExactFlatState out;
    auto fill = [&out](const auto& r) {
        for (int i = 0; i < 3; ++i) {
            out.euler_rad[i] = r.euler[i];
            out.eulerRate_radps[i] = r.eulerRate[i];
            out.omega_radps[i] = r.omega[i];
            out.omegaDot_radps2[i] = r.omegaDot[i];
        }
    };
    if (withJacobian) {
        Dual f[kExactFeatureCount];
        for (int i = 0; i < kExactFeatureCount; ++i) f[i] = Dual(feat[i], i);
        const ExactResult<Dual> r = exactMap(airframe, f);
        out.wrench = {r.T.v, r.tau[0].v, r.tau[1].v, r.tau[2].v};
        out.jacobian.row(0) = r.T.g.transpose();
        for (int i = 0; i < 3; ++i) out.jacobian.row(i + 1) = r.tau[i].g.transpose();
        fill(r);
    } else {
        double f[kExactFeatureCount];
        for (int i = 0; i < kExactFeatureCount; ++i) f[i] = feat[i];
        const ExactResult<double> r = exactMap(airframe, f);
        out.wrench = {r.T, r.tau[0], r.tau[1], r.tau[2]};
        out.jacobian.setZero();
        fill(r);
    }
    return out;
}

Eigen::Vector4d exactFlatWrench(const Airframe& airframe, const FlatOutputSample& s) {
    return exactFlatState(airframe, s).wrench;
}

ExactFlatState exactFlatState(const Airframe& airframe, const PlannerAerodynamics& air, const FlatOutputSample& sample,
                              bool withJacobian, int wind) {
    if (!air.enabled) return exactFlatState(airframe, sample, withJacobian);
    const ExactFeatures feat = exactFeatures(sample);
    const Eigen::Vector3d velocity(sample.dq[0], sample.dq[1], sample.dq[2]);
    const AirConstants k = airConstants(airframe, air, wind);
    const BalanceSolution sol = solveForceBalance(airframe, k, feat, velocity);
    ExactFlatState out;
    double force[3], moment[3];
    auto fill = [&](const auto& r) {
        for (int i = 0; i < 3; ++i) {
            out.euler_rad[i] = r.euler[i];
            out.eulerRate_radps[i] = r.eulerRate[i];
            out.omega_radps[i] = r.omega[i];
            out.omegaDot_radps2[i] = r.omegaDot[i];
            out.aeroForce_N[i] = force[i];
            out.aeroMoment_Nm[i] = moment[i];
        }
    };
    if (withJacobian) {
        AirDual f[kAirInputCount];
        for (int i = 0; i < kExactFeatureCount; ++i) f[i] = AirDual(feat[i], i);
        for (int i = 0; i < 3; ++i) f[kExactFeatureCount + i] = AirDual(velocity[i], kExactFeatureCount + i);
        const ExactResult<AirDual> r = exactMapInAir(airframe, k, sol, f, force, moment, out.rotorSpeed_radps);
        out.wrench = {r.T.v, r.tau[0].v, r.tau[1].v, r.tau[2].v};
        const AirDual* u[4] = {&r.T, &r.tau[0], &r.tau[1], &r.tau[2]};
        for (int i = 0; i < 4; ++i) {
            out.jacobian.row(i) = u[i]->g.head<kExactFeatureCount>().transpose();
            out.velocityJacobian.row(i) = u[i]->g.tail<3>().transpose();
        }
        fill(r);
    } else {
        double f[kAirInputCount];
        for (int i = 0; i < kExactFeatureCount; ++i) f[i] = feat[i];
        for (int i = 0; i < 3; ++i) f[kExactFeatureCount + i] = velocity[i];
        const ExactResult<double> r = exactMapInAir(airframe, k, sol, f, force, moment, out.rotorSpeed_radps);
        out.wrench = {r.T, r.tau[0], r.tau[1], r.tau[2]};
        out.jacobian.setZero();
        fill(r);
    }
    return out;
}

Eigen::Vector4d exactFlatWrench(const Airframe& airframe, const PlannerAerodynamics& air, const FlatOutputSample& s,
                                int wind) {
    return exactFlatState(airframe, air, s, false, wind).wrench;
}

void validatePlannerAerodynamics(const PlannerAerodynamics& air, const std::string& path) {
    const auto field = [&](const char* key) { return path.empty() ? std::string(key) : path + "." + key; };
    const auto number = [](double v) {
        char text[32];
        std::snprintf(text, sizeof text, "%g", v);
        return std::string(text);
    };
    if (!(air.airDensity_kgpm3 >= 0.01 && air.airDensity_kgpm3 <= 2.0))
        throw ValidationError(field("air_density"),
                              "must be between 0.01 and 2 kg/m^3, got " + number(air.airDensity_kgpm3));
    if (air.designWinds_mps.size() > static_cast<std::size_t>(kMaxDesignWinds))
        throw ValidationError(field("design_winds"), "must list at most " + std::to_string(kMaxDesignWinds) +
                                                         " winds, got " + std::to_string(air.designWinds_mps.size()));
    for (std::size_t w = 0; w < air.designWinds_mps.size(); ++w) {
        const std::string wp = field("design_winds") + "[" + std::to_string(w) + "]";
        const Eigen::Vector3d& v = air.designWinds_mps[w];
        for (int i = 0; i < 3; ++i)
            if (!std::isfinite(v[i]))
                throw ValidationError(wp + "[" + std::to_string(i) + "]",
                                      "must be a finite number, got " + number(v[i]));
        if (v.norm() > kMaxDesignWind_mps)
            throw ValidationError(wp, "must be at most " + number(kMaxDesignWind_mps) +
                                          " m/s in magnitude (a plausible wind), got " + number(v.norm()) + " m/s");
    }
    if (!air.enabled && !air.designWinds_mps.empty())
        throw ValidationError(field("aerodynamics"),
                              "must be true for design winds: without aerodynamics the air exerts no force");
}

FlatOutputSample flatSampleOfFeatures(const ExactFeatures& f) {
    FlatOutputSample s;
    for (int a = 0; a < 3; ++a) {
        s.d2q[a] = f[a];
        s.d3q[a] = f[3 + a];
        s.d4q[a] = f[6 + a];
    }
    s.q[3] = f[9];
    s.dq[3] = f[10];
    s.d2q[3] = f[11];
    return s;
}

const char* wrenchModelName(WrenchModel m) { return m == WrenchModel::Linearised ? "linearised" : "exact"; }

WrenchModel parseWrenchModel(const std::string& text, const std::string& field) {
    if (text == "linearised") return WrenchModel::Linearised;
    if (text == "exact") return WrenchModel::Exact;
    throw ValidationError(field, "must be \"linearised\" or \"exact\", got \"" + text + "\"");
}

}  // namespace mavrisk::planning
