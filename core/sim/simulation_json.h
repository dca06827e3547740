#pragma once
// The project file's `simulation` block: settings of the closed-loop run and its reference, read
// key by key with errors naming the field and the value.
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/sim/simulation.h"
#include "core/trajectory.h"

namespace mavrisk::sim {

// The reference flown until planned trajectories are stored in projects.
struct ReferenceSpec {
    enum class Kind { Viviani, Hold };
    Kind kind = Kind::Viviani;
    // z0 = 3 m: the Viviani curve reaches z0 - 2a, so with a = 1 m its lowest point is 1 m up.
    VivianiCurveParams viviani{1.0, 3.0, 0.0, 20.0};
    Eigen::Vector4d hold{0.0, 0.0, 1.0, 0.0};  // [x, y, z, psi] of a set point
    double holdDuration_s = 10.0;
};

struct SimulationSetup {
    SimulationSettings settings;
    ReferenceSpec reference;
};

// `rotorCount` checks fault events. Fault rotors are numbered from 1 in the file.
SimulationSetup simulationSetupFromJson(const nlohmann::json& block, int rotorCount,
                                        const std::string& path = "simulation");
nlohmann::json simulationSetupToJson(const SimulationSetup& setup);

std::unique_ptr<Trajectory> makeReference(const ReferenceSpec& spec);
// Times for e_R (49): the Viviani's 21 mission waypoints, or 21 times uniform over a hold.
std::vector<double> referenceErrorSampleTimes(const ReferenceSpec& spec);

AllocationMethod parseAllocationMethod(const std::string& name, const std::string& field);  // "pinv" | "bvls"

}  // namespace mavrisk::sim
