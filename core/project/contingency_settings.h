#pragma once
// How a flight uses contingency (core/project/contingency_flight.h): off, the tree planned before
// take-off, or branches planned online at each detection.
#include <string>

#include "core/planning/contingency.h"

namespace mavrisk {

enum class ContingencyMode { Off, Tree, Online };
const char* contingencyModeName(ContingencyMode mode);  // "off" | "tree" | "online"
// ValidationError naming `field` for anything else.
ContingencyMode parseContingencyMode(const std::string& text, const std::string& field);

// Which precomputed branch a tree flight takes at a detection between two grid times.
//   next     the cell at or after the detection: the plan is followed until that cell's detection
//            time, where its branch starts on the plan's state (the reference is continuous there);
//            up to one grid step of extra latency.
//   earlier  the cell at or before it, joined from the reference over `blend_s` (its start lies
//            behind the vehicle by up to one grid step of motion).
enum class TreeJoin { Next, Earlier };
const char* treeJoinName(TreeJoin join);  // "next" | "earlier"
TreeJoin parseTreeJoin(const std::string& text, const std::string& field);

struct ContingencyFlightSettings {
    ContingencyMode mode = ContingencyMode::Off;
    double latency_s = 0.05;   // online: the switch takes effect this long after the detection
    double blend_s = 0.5;      // tree: the reference joins the branch over this time
    double hold_s = 2.0;       // the flight goes on this long after a stop branch's end
    double treeStep_s = 0.25;  // tree: the fault-time grid of the tree
    TreeJoin treeJoin = TreeJoin::Next;
    // At a detection while the flight follows its plan: keep the plan when what is left of it stays
    // in the detected mode's set on the exact wrench (readiness margin >= minus the planner's
    // violation tolerance at every sample from the detection on); branch only where it does not.
    bool keepReadyPlan = false;
    planning::BranchSettings branch;
    bool operator==(const ContingencyFlightSettings&) const = default;
};
// The mode with what differs from the defaults, for labels: "off", "online", "tree, schedule pace,
// stop x1.5, ready plan kept".
std::string contingencyDescription(const ContingencyFlightSettings& settings);
// Throws ValidationError naming the field under `path` ("contingency.latency").
void validateContingencyFlightSettings(const ContingencyFlightSettings& settings, const std::string& path);

}  // namespace mavrisk
