#pragma once
// Rotor-fault cases, named as in the paper (M1, M16, M123; rotors count from 1 for users).
#include <Eigen/Core>
#include <string>
#include <vector>

namespace mavrisk {

struct RotorFault {
    int rotor = 0;        // 0-based
    double capacity = 0;  // remaining capacity theta in [0, 1); 0 = failed
};

struct FaultCase {
    std::vector<RotorFault> faults;  // empty: healthy
    int order() const { return static_cast<int>(faults.size()); }
    // "healthy", "M16", "M3@40%" for partial faults; rotors above 9 are separated ("M1-12").
    std::string name() const;
    std::vector<int> failedRotors1() const;  // 1-based rotor numbers
    // Capacity vector: `base` (the airframe's own capacities) with these faults applied.
    Eigen::VectorXd capacity(const Eigen::VectorXd& base) const;
};

// Healthy case, then every combination of order 1..maxOrder in lexicographic order (M1, M2, ...,
// M12, M13, ...). Throws ValidationError when maxOrder is outside [0, rotorCount].
std::vector<FaultCase> enumerateFaultCases(int rotorCount, int maxOrder);

// Parses a user spec: "1,6" (rotors 1 and 6 failed), "3:0.4" (rotor 3 at 40 %), "M16", "M1-12",
// "healthy". Throws ValidationError naming the spec and the problem.
FaultCase parseFaultSpec(const std::string& spec, int rotorCount);

}  // namespace mavrisk
