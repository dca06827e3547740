#pragma once
// Reference helpers for the simulation: constant set points and the Viviani waypoint times.
#include <memory>
#include <vector>

#include "core/analysis/trajectory.h"

namespace mavrisk::sim {

// Holds q = [x, y, z, psi] with all derivatives zero for `duration_s` (hover, step responses).
std::unique_ptr<Trajectory> makeHoldTrajectory(const Eigen::Vector4d& q, double duration_s);

// A reference on the flight's clock that follows `branch` (its t = 0 at `branchStart_s`) and joins
// it smoothly from `from` at `at_s`: the difference from - branch in position, velocity and
// acceleration (yaw: angle, rate and acceleration) decays to 0 over `blend_s` along a quintic, so the
// reference is C2 at the switch. blend_s = 0: the branch as it is from at_s on.
std::shared_ptr<const Trajectory> makeRejoinedTrajectory(std::shared_ptr<const Trajectory> branch, double branchStart_s,
                                                         const FlatOutputSample& from, double at_s, double blend_s);

// Times at which the Viviani reference passes its `count` waypoints uniformly spaced in the curve
// parameter s (the paper's 21 mission points, Sec. 5.4), for e_R of eq. (49).
std::vector<double> vivianiWaypointTimes(const VivianiCurveParams& params, int count = 21);

}  // namespace mavrisk::sim
