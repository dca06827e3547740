#pragma once
// More mission generators beside the paper's Viviani curve (mission.h): a circle, a figure-eight
// (lemniscate of Gerono or Bernoulli), and waypoints read from / written to CSV. Every generator
// validates its settings (ValidationError naming the field) and returns waypoints with weight 1,
// constant yaw and no explicit times (uniform over the mission time).
#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>

#include "core/planning/mission.h"

namespace mavrisk::planning {

struct CircleMissionSettings {
    Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();  // (x, y) of the centre
    double radius_m = 10.0;
    double height_m = 10.0;  // z of every waypoint
    double yaw_rad = 0.0;
    int waypointCount = 21;
    // Closed: the last waypoint repeats the first (a full loop, count - 1 intervals); open: count
    // distinct points, 2 pi / count apart, the loop not closed.
    bool closed = true;
    double duration_s = 20.0;
};
// Waypoint i at angle 2 pi i / (count - 1) (closed) or 2 pi i / count (open), counter-clockwise
// from the +x side of the centre.
Mission makeCircleMission(const CircleMissionSettings& settings);

enum class LemniscateKind { Gerono, Bernoulli };
struct FigureEightMissionSettings {
    LemniscateKind kind = LemniscateKind::Gerono;
    Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();  // the crossing point
    double size_m = 10.0;                                // a: half the width along x
    double height_m = 10.0;
    double yaw_rad = 0.0;
    int waypointCount = 21;
    double duration_s = 20.0;
};
// Closed curve through the centre, uniform in the parameter t in [0, 2 pi] (first = last = centre):
//   Gerono:    x = a sin t,                 y = a sin t cos t
//   Bernoulli: x = a sin t / (1 + cos^2 t), y = a sin t cos t / (1 + cos^2 t)
Mission makeFigureEightMission(const FigureEightMissionSettings& settings);

// CSV waypoints: columns x, y, z [m], then optionally psi [rad], weight alpha_i and time [s], in
// this order. A first line whose first field is not a number is a header; a header may name the
// columns in any order (x, y, z required; psi, weight, time optional; unknown names rejected).
// Empty psi / weight / time cells mean 0 rad / 1 / no time. Blank lines and lines starting with
// '#' are skipped. Errors: ValidationError("waypoints.csv line 4, column z", "'abc' is not a
// number"). When times are given the mission's duration is the last time. The mission is validated.
Mission missionFromCsv(const std::string& text, const std::string& source = "waypoints.csv");
// Reads the file (FileError when it cannot be read); `source` in messages is the file name.
Mission loadMissionCsv(const std::filesystem::path& path);
// Header x,y,z,psi,weight[,time], 17 significant digits: missionFromCsv(missionToCsv(m)) == m.
std::string missionToCsv(const Mission& mission);

}  // namespace mavrisk::planning
