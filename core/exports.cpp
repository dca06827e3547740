#include "core/exports.h"

#include <cstdio>
#include <sstream>

#include "core/actuation.h"
#include "core/json_fields.h"

namespace mavrisk {

using mavrisk::jsonio::toJsonArray;
using nlohmann::json;

namespace {
json weakDirectionsToJson(const std::vector<WeakDirection>& weak) {
    json out = json::array();
    for (const WeakDirection& w : weak)
        out.push_back({{"normal", toJsonArray(w.normal)},
                       {"slack", w.slack},
                       {"kind", w.equality ? "equality" : "facet"},
                       {"blocked", w.blocked},
                       {"description", describeWeakDirection(w)}});
    return out;
}
}  // namespace

nlohmann::json hoverAnalysisToJson(const HoverAnalysis& h) {
    json failed = json::array();
    for (int r : h.fault.failedRotors1()) failed.push_back(r);
    return {{"fault", h.fault.name()},
            {"order", h.fault.order()},
            {"failed", failed},
            {"capacity", toJsonArray(h.capacity)},
            {"e_p", toJsonArray(h.ep)},
            {"e_p_yaw_free", toJsonArray(h.epYawFree)},
            {"e_p_norm", h.ep.norm()},
            {"e_p_yaw_free_norm", h.epYawFree.norm()},
            {"class", hoverClassName(h.hoverClass)},
            {"paper_class", hoverClassName(h.paperClass)},
            {"margin", h.margin},
            {"weak_directions", weakDirectionsToJson(h.weakDirections)},
            {"facets", h.facets},
            {"set_dimension", h.setDimension},
            {"omega", toJsonArray(h.omegaSquared.cwiseSqrt())},
            {"converged", h.converged}};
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
    const ActuationMatrix A = actuationMatrix(airframe);
    json rows = json::array();
    for (int i = 0; i < 4; ++i) rows.push_back(toJsonArray(Eigen::VectorXd(A.row(i).transpose())));
    json cases = json::array();
    for (const HoverAnalysis& h : table.cases) cases.push_back(hoverAnalysisToJson(h));
    return {{"airframe",
             {{"name", airframe.name},
              {"rotors", airframe.rotorCount()},
              {"mass", airframe.mass_kg},
              {"gravity", airframe.gravity_mps2}}},
            {"hover", {{"u_ref", toJsonArray(hoverWrench(airframe))}, {"units", {"N", "N m", "N m", "N m"}}}},
            {"actuation_matrix", rows},
            {"sign_convention", "e_p = u_ref - A diag(theta) Omega* (eq. 31); the paper's tables print -e_p"},
            {"zero_tolerance", settings.zeroTolerance * std::max(1.0, hoverWrench(airframe).norm())},
            {"margin_tolerance", settings.marginTolerance * std::max(1.0, hoverWrench(airframe).norm())},
            {"weak_direction_axes", {"T [N]", "tau_x [N m]", "tau_y [N m]", "tau_z [N m]"}},
            {"cases", cases},
            {"summary", summaryToJson(table.summary)}};
}

std::string faultTableToCsv(const FaultTable& table) {
    std::ostringstream out;
    out << "fault,order,failed,class,paper_class,e_T [N],e_tau_x [N m],e_tau_y [N m],e_tau_z [N m],"
           "yaw_free_e_T [N],yaw_free_e_tau_x [N m],yaw_free_e_tau_y [N m],margin,facets,set_dimension,"
           "weak_directions\n";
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
        for (int i = 0; i < 3; ++i) out << ',' << num(h.epYawFree[i]);
        out << ',' << num(h.margin) << ',' << h.facets << ',' << h.setDimension << ",\"";
        // Quoted, '; '-separated; empty when hover is not reachable.
        for (std::size_t k = 0; k < h.weakDirections.size(); ++k)
            out << (k ? "; " : "") << describeWeakDirection(h.weakDirections[k]);
        out << "\"\n";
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
