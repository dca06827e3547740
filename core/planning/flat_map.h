#pragma once
// The flat maps: the wrench [T, tau_x, tau_y, tau_z] a planned flat-output sample needs.
// The one place for these equations.
#include <Eigen/Core>

#include "core/airframe.h"
#include "core/trajectory.h"

namespace mavrisk::planning {

// Linearised flat mapping (Sec. 2.4): wrench = [m g, 0, 0, 0] + M(psi) [z'', x'''', y'''', psi''].
Eigen::Matrix4d flatWrenchMatrix(const Airframe& airframe, double psiRef_rad);
Eigen::Vector4d flatWrench(const Airframe& airframe, const FlatOutputSample& s, double psiRef_rad);

}  // namespace mavrisk::planning
