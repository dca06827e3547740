#include "core/analysis/exports.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/analysis/actuation.h"
#include "core/base/json_fields.h"
#include "core/base/json_writer.h"

namespace mavrisk {

using mavrisk::jsonio::toJsonArray;
using nlohmann::json;

namespace {
json weakDirectionsToJson(const std::vector<WeakDirection>& weak, bool sixD) {
    json out = json::array();
    for (const WeakDirection& w : weak) {
        json normal = toJsonArray(w.normal);
        if (sixD)
            for (int i = 0; i < 2; ++i) normal.push_back(w.normalLateral[i]);
        out.push_back({{"normal", normal},
                       {"slack", w.slack},
                       {"kind", w.equality ? "equality" : "facet"},
                       {"blocked", w.blocked},
                       {"description", describeWeakDirection(w)}});
    }
    return out;
}

json wrench6Axes() {
    json axes = json::array();
    for (int i = 0; i < 6; ++i) axes.push_back(wrench6AxisName(i));
    return axes;
}
}  // namespace

nlohmann::json lateralForceToJson(const HoverAnalysis& h) {
    return {{"force", toJsonArray(h.lateralForce_N)},
            {"magnitude", h.lateralForce_N.norm()},
            {"fraction_of_weight", h.lateralForceFraction},
            {"minimum_magnitude", h.minimumLateralForce_N},
            {"minimum_fraction_of_weight", h.minimumLateralForceFraction}};
}

nlohmann::json hoverAnalysisToJson(const HoverAnalysis& h) {
    json failed = json::array();
    for (int r : h.fault.failedRotors1()) failed.push_back(r);
    const bool sixD = h.wrench == WrenchModel::Full6D;
    json j = {{"fault", h.fault.name()},
              {"order", h.fault.order()},
              {"failed", failed},
              {"capacity", toJsonArray(h.capacity)},
              {"e_p", sixD ? toJsonArray(h.ep6()) : toJsonArray(h.ep)},
              {"e_p_yaw_free", sixD ? toJsonArray(h.epYawFree5()) : toJsonArray(h.epYawFree)},
              {"e_p_norm", sixD ? h.ep6().norm() : h.ep.norm()},
              {"e_p_yaw_free_norm", sixD ? h.epYawFree5().norm() : h.epYawFree.norm()},
              {"class", hoverClassName(h.hoverClass)},
              {"paper_class", hoverClassName(h.paperClass)},
              {"margin", h.margin},
              {"weak_directions", weakDirectionsToJson(h.weakDirections, sixD)},
              {"facets", h.facets},
              {"set_dimension", h.setDimension},
              {"omega", toJsonArray(h.omegaSquared.cwiseSqrt())},
              {"converged", h.converged}};
    if (sixD) {
        j["wrench_dimension"] = h.wrenchDimension;
        j["lateral_force"] = lateralForceToJson(h);
    } else if (h.tiltedAxes) {
        j["neglected_lateral_force"] = lateralForceToJson(h);
    }
    return j;
}

namespace {
// A finite number, or null (an infinite condition number or hover thrust ratio).
json finiteOrNull(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
}  // namespace

nlohmann::json faultAuditToJson(const Airframe& airframe, const FaultAudit& audit) {
    json cases = json::array();
    json nearSingular = json::array(), thrustShort = json::array();
    for (const FaultAuditCase& c : audit.cases) {
        json failed = json::array();
        for (int r : c.fault.failedRotors1()) failed.push_back(r);
        const AllocationAfterRemoval& a = c.allocation;
        json yaw = nullptr;
        if (c.yaw)
            yaw = {{"torque_min", c.yaw->torqueMin_Nm},
                   {"torque_max", c.yaw->torqueMax_Nm},
                   {"authority", c.yaw->authority_Nm},
                   {"authority_fraction", c.yaw->authorityFraction}};
        cases.push_back(
            {{"fault", c.fault.name()},
             {"order", c.fault.order()},
             {"failed", failed},
             {"allocation",
              {{"rotors_left", a.rotorsLeft},
               {"rank", a.rank},
               {"condition_number", finiteOrNull(a.conditionNumber)},
               {"near_singular", a.nearSingular},
               {"pseudo_inverse_gain", toJsonArray(a.pseudoInverseGain)},
               {"gain_growth", a.gainGrowth},
               {"closest_rows",
                {{"rows", {wrenchAxisName(a.closestRowA), wrenchAxisName(a.closestRowB)}},
                 {"angle_deg", a.closestRowAngle_deg}}},
               {"weakest_row", {{"row", wrenchAxisName(a.weakestRow)}, {"angle_deg", a.weakestRowAngle_deg}}}}},
             {"hover", {{"class", hoverClassName(c.hoverClass)}, {"margin", c.margin}}},
             {"hover_thrust_ratio", finiteOrNull(c.hoverThrustRatio)},
             {"yaw", yaw},
             {"px4",
              {{"ca_failure_mode", c.px4.failureMode ? json(*c.px4.failureMode) : json(nullptr)},
               {"reason", c.px4.reason},
               {"stop_opposite", c.px4.stopOpposite},
               {"opposite_rotor", c.px4.oppositeRotor >= 0 ? json(c.px4.oppositeRotor + 1) : json(nullptr)},
               {"opposite_reason", c.px4.oppositeReason}}},
             {"ardupilot",
              {{"thrust_margin_ok", c.ardupilot.thrustMarginOk},
               {"required_thrust_to_weight", finiteOrNull(c.ardupilot.requiredThrustToWeight)},
               {"reason", c.ardupilot.reason}}}});
        if (a.nearSingular) nearSingular.push_back(c.fault.name());
        if (!c.ardupilot.thrustMarginOk) thrustShort.push_back(c.fault.name());
    }
    const FaultAuditSettings& s = audit.settings;
    return {{"airframe",
             {{"name", airframe.name},
              {"rotors", airframe.rotorCount()},
              {"mass", airframe.mass_kg},
              {"gravity", airframe.gravity_mps2}}},
            {"settings",
             {{"max_order", s.maxOrder},
              {"rank_tolerance", s.rankTolerance},
              {"condition_limit", s.conditionLimit},
              {"hover_thrust_limit", s.hoverThrustLimit},
              {"opposite_tolerance", s.oppositeTolerance}}},
            {"healthy_thrust_to_weight", audit.healthyThrustToWeight},
            {"cases", cases},
            {"summary",
             {{"cases", audit.cases.size()}, {"near_singular", nearSingular}, {"thrust_margin_short", thrustShort}}}};
}

nlohmann::json summaryToJson(const std::vector<OrderSummary>& summary) {
    json out = json::array();
    for (const OrderSummary& s : summary)
        out.push_back({{"order", s.order},
                       {"cases", s.cases},
                       {"controllable", s.controllable},
                       {"marginal", s.marginal},
                       {"stabilizable", s.stabilizable},
                       {"unstable", s.unstable},
                       {"paper_controllable", s.paperControllable()},
                       {"controllable_percent", s.percent(s.controllable)},
                       {"marginal_percent", s.percent(s.marginal)},
                       {"paper_controllable_percent", s.percent(s.paperControllable())},
                       {"lost_controllability_percent", s.percent(s.stabilizable + s.unstable)},
                       {"stabilizable_percent", s.percent(s.stabilizable)},
                       {"unstable_percent", s.percent(s.unstable)}});
    return out;
}

nlohmann::json faultTableToJson(const Airframe& airframe, const FaultTable& table,
                                const ControllabilitySettings& settings) {
    const bool sixD = table.wrench == WrenchModel::Full6D;
    json rows = json::array();
    if (sixD) {
        const ActuationMatrix6 A = actuationMatrix6(airframe);
        for (int i = 0; i < 6; ++i) rows.push_back(toJsonArray(Eigen::VectorXd(A.row(i).transpose())));
    } else {
        const ActuationMatrix A = actuationMatrix(airframe);
        for (int i = 0; i < 4; ++i) rows.push_back(toJsonArray(Eigen::VectorXd(A.row(i).transpose())));
    }
    json cases = json::array();
    for (const HoverAnalysis& h : table.cases) cases.push_back(hoverAnalysisToJson(h));
    const double scale = std::max(1.0, hoverWrench(airframe).norm());
    json j = {{"airframe",
               {{"name", airframe.name},
                {"rotors", airframe.rotorCount()},
                {"mass", airframe.mass_kg},
                {"gravity", airframe.gravity_mps2}}},
              {"wrench", wrenchModelName(table.wrench)},
              {"tilted_axes", table.tiltedAxes},
              {"actuation_matrix", rows},
              {"sign_convention", "e_p = u_ref - A diag(theta) Omega* (eq. 31); the paper's tables print -e_p"},
              {"zero_tolerance", settings.zeroTolerance * scale},
              {"margin_tolerance", settings.marginTolerance * scale},
              {"cases", cases},
              {"summary", summaryToJson(table.summary)}};
    if (sixD) {
        const AdmissibleSet6 healthy = computeAdmissibleSet6(airframe, Eigen::VectorXd::Ones(airframe.rotorCount()));
        json unactuated = json::array();
        for (const Wrench6& e : healthy.unactuated) unactuated.push_back(toJsonArray(e));
        j["hover"] = {{"u_ref", toJsonArray(hoverWrench6(airframe))}, {"units", {"N", "N m", "N m", "N m", "N", "N"}}};
        j["wrench_axes"] = wrench6Axes();
        j["yaw_free_axes"] = {"T [N]", "tau_x [N m]", "tau_y [N m]", "F_x [N]", "F_y [N]"};
        j["weak_direction_axes"] = wrench6Axes();
        j["wrench_space"] = {{"dimension", healthy.wrenchDimension()}, {"unactuated", unactuated}};
    } else {
        j["hover"] = {{"u_ref", toJsonArray(hoverWrench(airframe))}, {"units", {"N", "N m", "N m", "N m"}}};
        j["weak_direction_axes"] = {"T [N]", "tau_x [N m]", "tau_y [N m]", "tau_z [N m]"};
    }
    return j;
}

namespace {
// The streamed fault table: the members of faultTableToJson in the order its dump() writes them
// (the tree's keys sorted).
using jsonio::JsonWriter;

void writeLateralForce(JsonWriter& w, const HoverAnalysis& h) {
    w.beginObject();
    w.key("force").numberArray(h.lateralForce_N);
    w.field("fraction_of_weight", h.lateralForceFraction);
    w.field("magnitude", h.lateralForce_N.norm());
    w.field("minimum_fraction_of_weight", h.minimumLateralForceFraction);
    w.field("minimum_magnitude", h.minimumLateralForce_N);
    w.endObject();
}

void writeHoverAnalysis(JsonWriter& w, const HoverAnalysis& h) {
    const bool sixD = h.wrench == WrenchModel::Full6D;
    w.beginObject();
    w.key("capacity").numberArray(h.capacity);
    w.field("class", hoverClassName(h.hoverClass));
    w.field("converged", h.converged);
    if (sixD) {
        const Wrench6 ep = h.ep6();
        const Eigen::Matrix<double, 5, 1> yawFree = h.epYawFree5();
        w.key("e_p").numberArray(ep);
        w.field("e_p_norm", ep.norm());
        w.key("e_p_yaw_free").numberArray(yawFree);
        w.field("e_p_yaw_free_norm", yawFree.norm());
    } else {
        w.key("e_p").numberArray(h.ep);
        w.field("e_p_norm", h.ep.norm());
        w.key("e_p_yaw_free").numberArray(h.epYawFree);
        w.field("e_p_yaw_free_norm", h.epYawFree.norm());
    }
    w.field("facets", h.facets);
    w.key("failed").beginArray();
    for (int r : h.fault.failedRotors1()) w.value(r);
    w.endArray();
    w.field("fault", h.fault.name());
    if (sixD) {
        w.key("lateral_force");
        writeLateralForce(w, h);
    }
    w.field("margin", h.margin);
    if (!sixD && h.tiltedAxes) {
        w.key("neglected_lateral_force");
        writeLateralForce(w, h);
    }
    w.key("omega").beginArray();
    for (Eigen::Index i = 0; i < h.omegaSquared.size(); ++i) w.value(std::sqrt(h.omegaSquared[i]));
    w.endArray();
    w.field("order", h.fault.order());
    w.field("paper_class", hoverClassName(h.paperClass));
    w.field("set_dimension", h.setDimension);
    w.key("weak_directions").beginArray();
    for (const WeakDirection& d : h.weakDirections) {
        w.beginObject();
        w.field("blocked", d.blocked);
        w.field("description", describeWeakDirection(d));
        w.field("kind", d.equality ? "equality" : "facet");
        w.key("normal").beginArray();
        for (int i = 0; i < 4; ++i) w.value(d.normal[i]);
        if (sixD)
            for (int i = 0; i < 2; ++i) w.value(d.normalLateral[i]);
        w.endArray();
        w.field("slack", d.slack);
        w.endObject();
    }
    w.endArray();
    if (sixD) w.field("wrench_dimension", h.wrenchDimension);
    w.endObject();
}

void writeStrings(JsonWriter& w, std::initializer_list<const char*> items) {
    w.beginArray();
    for (const char* s : items) w.value(s);
    w.endArray();
}

void writeWrench6Axes(JsonWriter& w) {
    w.beginArray();
    for (int i = 0; i < 6; ++i) w.value(wrench6AxisName(i));
    w.endArray();
}

void writeSummary(JsonWriter& w, const std::vector<OrderSummary>& summary) {
    w.beginArray();
    for (const OrderSummary& s : summary) {
        w.beginObject();
        w.field("cases", s.cases);
        w.field("controllable", s.controllable);
        w.field("controllable_percent", s.percent(s.controllable));
        w.field("lost_controllability_percent", s.percent(s.stabilizable + s.unstable));
        w.field("marginal", s.marginal);
        w.field("marginal_percent", s.percent(s.marginal));
        w.field("order", s.order);
        w.field("paper_controllable", s.paperControllable());
        w.field("paper_controllable_percent", s.percent(s.paperControllable()));
        w.field("stabilizable", s.stabilizable);
        w.field("stabilizable_percent", s.percent(s.stabilizable));
        w.field("unstable", s.unstable);
        w.field("unstable_percent", s.percent(s.unstable));
        w.endObject();
    }
    w.endArray();
}
}  // namespace

void writeFaultTableJson(jsonio::JsonWriter& w, const Airframe& airframe, const FaultTable& table,
                         const ControllabilitySettings& settings) {
    const bool sixD = table.wrench == WrenchModel::Full6D;
    w.beginObject();
    w.key("actuation_matrix").beginArray();
    if (sixD) {
        const ActuationMatrix6 A = actuationMatrix6(airframe);
        for (int i = 0; i < 6; ++i) w.numberArray(A.row(i));
    } else {
        const ActuationMatrix A = actuationMatrix(airframe);
        for (int i = 0; i < 4; ++i) w.numberArray(A.row(i));
    }
    w.endArray();
    w.key("airframe").beginObject();
    w.field("gravity", airframe.gravity_mps2);
    w.field("mass", airframe.mass_kg);
    w.field("name", airframe.name);
    w.field("rotors", airframe.rotorCount());
    w.endObject();
    w.key("cases").beginArray();
    for (const HoverAnalysis& h : table.cases) writeHoverAnalysis(w, h);
    w.endArray();
    w.key("hover").beginObject();
    if (sixD) {
        w.key("u_ref").numberArray(hoverWrench6(airframe));
        w.key("units");
        writeStrings(w, {"N", "N m", "N m", "N m", "N", "N"});
    } else {
        w.key("u_ref").numberArray(hoverWrench(airframe));
        w.key("units");
        writeStrings(w, {"N", "N m", "N m", "N m"});
    }
    w.endObject();
    const double scale = std::max(1.0, hoverWrench(airframe).norm());
    w.field("margin_tolerance", settings.marginTolerance * scale);
    w.field("sign_convention", "e_p = u_ref - A diag(theta) Omega* (eq. 31); the paper's tables print -e_p");
    w.key("summary");
    writeSummary(w, table.summary);
    w.field("tilted_axes", table.tiltedAxes);
    w.key("weak_direction_axes");
    if (sixD)
        writeWrench6Axes(w);
    else
        writeStrings(w, {"T [N]", "tau_x [N m]", "tau_y [N m]", "tau_z [N m]"});
    w.field("wrench", wrenchModelName(table.wrench));
    if (sixD) {
        w.key("wrench_axes");
        writeWrench6Axes(w);
        const AdmissibleSet6 healthy = computeAdmissibleSet6(airframe, Eigen::VectorXd::Ones(airframe.rotorCount()));
        w.key("wrench_space").beginObject();
        w.field("dimension", healthy.wrenchDimension());
        w.key("unactuated").beginArray();
        for (const Wrench6& e : healthy.unactuated) w.numberArray(e);
        w.endArray();
        w.endObject();
        w.key("yaw_free_axes");
        writeStrings(w, {"T [N]", "tau_x [N m]", "tau_y [N m]", "F_x [N]", "F_y [N]"});
    }
    w.field("zero_tolerance", settings.zeroTolerance * scale);
    w.endObject();
}

std::string faultTableToJsonText(const Airframe& airframe, const FaultTable& table,
                                 const ControllabilitySettings& settings, int indent) {
    std::string text;
    text.reserve(4096 + 1536 * table.cases.size());  // about the size of an octocopter's case at indent 2
    jsonio::JsonWriter w(text, indent);
    writeFaultTableJson(w, airframe, table, settings);
    w.finish();
    text += '\n';
    return text;
}

std::string faultTableToCsv(const FaultTable& table) {
    const bool sixD = table.wrench == WrenchModel::Full6D;
    const bool neglected = !sixD && table.tiltedAxes;
    std::ostringstream out;
    out << "fault,order,failed,class,paper_class,e_T [N],e_tau_x [N m],e_tau_y [N m],e_tau_z [N m],"
        << (sixD ? "e_F_x [N],e_F_y [N]," : "") << "yaw_free_e_T [N],yaw_free_e_tau_x [N m],yaw_free_e_tau_y [N m],"
        << (sixD ? "yaw_free_e_F_x [N],yaw_free_e_F_y [N]," : "") << "margin,facets,set_dimension,weak_directions"
        << (neglected ? ",neglected_F_x [N],neglected_F_y [N],neglected_F_xy [N],neglected_fraction_of_weight" : "")
        << "\n";
    char buf[64];
    auto num = [&](double v) {
        std::snprintf(buf, sizeof buf, "%.10g", v);
        return std::string(buf);
    };
    for (const HoverAnalysis& h : table.cases) {
        std::string failed;
        for (int r : h.fault.failedRotors1()) {
            if (!failed.empty()) failed += ' ';  // (not a + b: GCC 12 warns falsely about that)
            failed += std::to_string(r);
        }
        out << h.fault.name() << ',' << h.fault.order() << ',' << failed << ',' << hoverClassName(h.hoverClass) << ','
            << hoverClassName(h.paperClass);
        for (int i = 0; i < 4; ++i) out << ',' << num(h.ep[i]);
        if (sixD)
            for (int i = 0; i < 2; ++i) out << ',' << num(h.epLateral[i]);
        for (int i = 0; i < 3; ++i) out << ',' << num(h.epYawFree[i]);
        if (sixD)
            for (int i = 0; i < 2; ++i) out << ',' << num(h.epYawFreeLateral[i]);
        out << ',' << num(h.margin) << ',' << h.facets << ',' << h.setDimension << ",\"";
        // Quoted, '; '-separated; empty when hover is not reachable.
        for (std::size_t k = 0; k < h.weakDirections.size(); ++k)
            out << (k ? "; " : "") << describeWeakDirection(h.weakDirections[k]);
        out << '"';
        if (neglected)
            out << ',' << num(h.lateralForce_N[0]) << ',' << num(h.lateralForce_N[1]) << ','
                << num(h.lateralForce_N.norm()) << ',' << num(h.lateralForceFraction);
        out << "\n";
    }
    return out.str();
}

nlohmann::json facetsToJson(const AdmissibleSet& set) {
    json facets = json::array();
    for (const Facet& f : set.hRepresentation())
        facets.push_back({{"normal", toJsonArray(f.normal)}, {"offset", f.offset}});
    json rotors = json::array();
    for (int r : set.generatorRotor) rotors.push_back(r + 1);
    return {{"dimension", set.dimension},       {"has_interior", set.hasInterior()},
            {"facet_count", set.facets.size()}, {"equality_count", set.equalities.size()},
            {"generator_rotors", rotors},       {"inequalities", facets}};
}

nlohmann::json facetsToJson(const AdmissibleSet6& set) {
    json facets = json::array();
    for (const Facet6& f : set.hRepresentation())
        facets.push_back({{"normal", toJsonArray(f.normal)}, {"offset", f.offset}});
    json rotors = json::array();
    for (int r : set.generatorRotor) rotors.push_back(r + 1);
    json unactuated = json::array();
    for (const Wrench6& e : set.unactuated) unactuated.push_back(toJsonArray(e));
    return {{"dimension", set.dimension},
            {"wrench_dimension", set.wrenchDimension()},
            {"has_interior", set.hasInterior()},
            {"facet_count", set.facets.size()},
            {"equality_count", set.equalities.size()},
            {"unactuated", unactuated},
            {"generator_rotors", rotors},
            {"axes", wrench6Axes()},
            {"inequalities", facets}};
}

nlohmann::json meshToJson(const PolytopeMesh& mesh) {
    json v = json::array(), f = json::array();
    const int dims = static_cast<int>(mesh.axes.size());
    for (const auto& p : mesh.vertices) {
        json c = json::array();
        for (int k = 0; k < dims; ++k) c.push_back(p[k]);
        v.push_back(c);
    }
    for (const auto& face : mesh.faces) f.push_back(face);
    return {{"axes", mesh.axes}, {"dimension", mesh.dimension}, {"vertices", v}, {"faces", f}};
}

std::string meshToObj(const PolytopeMesh& mesh, const std::string& name) {
    std::ostringstream out;
    out.precision(12);
    out << "# MAV Risk Studio admissible-set section: " << name << "\n# axes:";
    for (const auto& a : mesh.axes) out << " " << a;
    out << "\no " << name << "\n";
    for (const auto& p : mesh.vertices) out << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    for (const auto& f : mesh.faces) {
        out << 'f';
        for (int i : f) out << ' ' << i + 1;
        out << '\n';
    }
    return out.str();
}

std::string meshToVtp(const PolytopeMesh& mesh) {
    std::ostringstream out;
    out.precision(12);
    std::size_t connectivity = 0;
    for (const auto& f : mesh.faces) connectivity += f.size();
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" "
           "byte_order=\"LittleEndian\">\n<PolyData>\n"
        << "<Piece NumberOfPoints=\"" << mesh.vertices.size()
        << "\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"" << mesh.faces.size()
        << "\">\n<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (const auto& p : mesh.vertices) out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    out << "</DataArray>\n</Points>\n<Polys>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
    for (const auto& f : mesh.faces) {
        for (int i : f) out << i << ' ';
        out << '\n';
    }
    out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
    std::size_t off = 0;
    for (const auto& f : mesh.faces) out << (off += f.size()) << ' ';
    out << "\n</DataArray>\n</Polys>\n</Piece>\n</PolyData>\n</VTKFile>\n";
    (void)connectivity;
    return out.str();
}

}  // namespace mavrisk
