#include <Eigen/Dense>

#include "core/analysis/actuation.h"

namespace mavrisk {

ActuationMatrix actuationMatrix(const Airframe& airframe) {
    ActuationMatrix A(4, airframe.rotorCount());
    for (int i = 0; i < airframe.rotorCount(); ++i) {
        const Rotor& r = airframe.rotors[i];
        const Eigen::Vector3d a = r.axis.normalized();
        const double b = r.effectiveThrustCoefficient();
        A(0, i) = b * a.z();  // thrust along body z
        A.block<3, 1>(1, i) = b * r.position_m.cross(a) + yawSign(r.spin) * r.dragCoefficient * a;
    }
    return A;
}

ActuationMatrix applyCapacity(const ActuationMatrix& A, const Eigen::VectorXd& theta) { return A * theta.asDiagonal(); }

Eigen::Vector4d hoverWrench(const Airframe& airframe) { return {airframe.hoverThrust_N(), 0, 0, 0}; }

}  // namespace mavrisk
