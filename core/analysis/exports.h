#pragma once
// Machine-readable exports shared by the CLI and the studio (fields documented in docs/cli.md).
#include <nlohmann/json.hpp>
#include <string>

#include "core/analysis/admissible_set.h"
#include "core/analysis/controllability.h"
#include "core/analysis/fault_audit.h"
#include "core/analysis/hull_cgal.h"
#include "core/base/json_writer.h"

namespace mavrisk {

nlohmann::json hoverAnalysisToJson(const HoverAnalysis& h);
// {force [F_x, F_y] N, magnitude N, fraction_of_weight}: the lateral force of the case's Omega*.
nlohmann::json lateralForceToJson(const HoverAnalysis& h);
// {airframe, hover, actuation_matrix, sign_convention, tolerance, cases, summary}
nlohmann::json faultTableToJson(const Airframe& airframe, const FaultTable& table,
                                const ControllabilitySettings& settings);
// The same document written as it is produced (no tree), followed by a newline: the bytes of
// faultTableToJson(...).dump(indent) but for the rare number dump() does not write as the shortest
// round trip (core/base/json_writer.h).
std::string faultTableToJsonText(const Airframe& airframe, const FaultTable& table,
                                 const ControllabilitySettings& settings, int indent = 2);
// The document as one value of `w`.
void writeFaultTableJson(jsonio::JsonWriter& w, const Airframe& airframe, const FaultTable& table,
                         const ControllabilitySettings& settings);
// One row per case; header names carry units.
std::string faultTableToCsv(const FaultTable& table);
nlohmann::json summaryToJson(const std::vector<OrderSummary>& summary);
// {airframe, settings, healthy_thrust_to_weight, cases, summary}: the pre-flight fault audit (mavrisk audit).
nlohmann::json faultAuditToJson(const Airframe& airframe, const FaultAudit& audit);

nlohmann::json facetsToJson(const AdmissibleSet& set);
// The 6-D set: as above with 6-D normals, `wrench_dimension` (D), `unactuated` directions and `axes`.
nlohmann::json facetsToJson(const AdmissibleSet6& set);
nlohmann::json meshToJson(const PolytopeMesh& mesh);
// Wavefront OBJ and VTK XML PolyData (.vtp, ASCII) of a section, readable by ParaView.
std::string meshToObj(const PolytopeMesh& mesh, const std::string& name);
std::string meshToVtp(const PolytopeMesh& mesh);

}  // namespace mavrisk
