#include "core/planning/flat_map.h"

#include <cmath>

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

}  // namespace mavrisk::planning
