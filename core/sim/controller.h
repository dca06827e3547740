#pragma once
// PD tracking controller of Sec. 2.4 (eqs. 21, 23, 25-28) and control allocation (eq. 42 or the
// exact bounded least squares of eq. 31).
#include <Eigen/Core>

#include "core/bvls.h"
#include "core/sim/plant.h"
#include "core/trajectory.h"

namespace mavrisk::sim {

// Gains of the PD laws. Defaults: critically damped pairs, natural frequencies 4 rad/s (altitude),
// 2 rad/s (xy), 12 rad/s (roll, pitch) and 6 rad/s (yaw), well inside a 20 ms motor lag.
struct PdGains {
    double kpZ = 16.0, kdZ = 8.0;                    // eq. (21) [1/s^2, 1/s]
    double kpXY = 4.0, kdXY = 4.0;                   // eqs. (25), (28) [1/s^2, 1/s]
    Eigen::Vector3d kpAttitude{144.0, 144.0, 36.0};  // eq. (23), [roll, pitch, yaw] [1/s^2]
    Eigen::Vector3d kdAttitude{24.0, 24.0, 12.0};    // [1/s]
};

// What the controller measures (possibly with noise).
struct Measurement {
    Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
    Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();  // world frame
    Eigen::Vector3d euler_rad = Eigen::Vector3d::Zero();
    Eigen::Vector3d rates_radps = Eigen::Vector3d::Zero();  // body rates (gyroscope)
};

struct ControlOutput {
    Wrench demanded = Wrench::Zero();                        // [T, tau] from eqs. (21), (23)
    Eigen::Vector3d eulerRef_rad = Eigen::Vector3d::Zero();  // [phi_ref, theta_ref, psi_ref] of eq. (26)
};

class PdTrackingController {
public:
    PdTrackingController(const Airframe& airframe, const PdGains& gains);
    ControlOutput update(const FlatOutputSample& ref, const Measurement& meas) const;

private:
    PdGains gains_;
    double mass_kg_, gravity_mps2_;
    Eigen::Vector3d inertia_kgm2_;
};

enum class AllocationMethod { PseudoInverse, BoundedLeastSquares };
const char* allocationMethodName(AllocationMethod m);  // "pinv" / "bvls"

// Maps a demanded wrench to squared rotor-speed references in [0, omega_max^2] for the controller's
// belief theta_hat about the rotor capacities (B = A diag(theta_hat)).
class Allocator {
public:
    Allocator(const ActuationMatrix& A, const RotorVector& omegaMax_radps, AllocationMethod method);

    struct Result {
        RotorVector speedSquared;                                            // Omega_s [rad^2/s^2]
        Eigen::Matrix<bool, Eigen::Dynamic, 1, 0, kMaxRotors, 1> saturated;  // rotor at a speed limit
    };
    // `dither` (squared speeds), if given, adds its null-space part (wrench unchanged) before clipping.
    const Result& allocate(const Wrench& demanded, const RotorVector& thetaHat, const RotorVector* dither = nullptr);

    // d - B^+ B d: the part of a squared-speed perturbation that leaves the wrench unchanged.
    RotorVector nullSpaceComponent(const RotorVector& d, const RotorVector& thetaHat) const;

private:
    const Result& pseudoInverse(const Wrench& demanded, const RotorVector& thetaHat, const RotorVector* offset);
    const Result& boundedLeastSquares(const Wrench& demanded, const RotorVector& thetaHat, const RotorVector* offset);

    ActuationMatrix A_;
    RotorVector upper_;  // omega_max^2
    AllocationMethod method_;
    Result result_;
    Eigen::VectorXd warmStart_;
};

}  // namespace mavrisk::sim
