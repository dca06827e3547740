// The mavrisk Python module: the engine's use cases with numpy arrays in and out (docs/python.md).
// Every function calls the same core function as the CLI command of its name; the summaries are the
// core's JSON (so they equal `mavrisk COMMAND --json`), the series are arrays.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/analysis/actuation.h"
#include "core/analysis/admissible_set.h"
#include "core/analysis/controllability.h"
#include "core/analysis/exports.h"
#include "core/analysis/faults.h"
#include "core/analysis/hull_cgal.h"
#include "core/analysis/wrench6d.h"
#include "core/base/errors.h"
#include "core/base/progress.h"
#include "core/campaign/campaign.h"
#include "core/planning/design_procedure.h"
#include "core/planning/plan_report.h"
#include "core/project/campaign_json.h"
#include "core/project/design_requests.h"
#include "core/project/flight.h"
#include "core/project/project.h"
#include "core/search/layout_search.h"
#include "core/search/search_json.h"
#include "core/sim/simulation.h"
#include "core/sim/simulation_json.h"
#include "core/sim/simulation_report.h"

namespace py = pybind11;
using namespace pybind11::literals;
using nlohmann::json;

namespace mavrisk::python {

namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// --- Exceptions ---------------------------------------------------------------------------------

PyObject* validationErrorType = nullptr;
PyObject* fileErrorType = nullptr;
PyObject* engineErrorType = nullptr;
PyObject* solverErrorType = nullptr;
PyObject* cancelledErrorType = nullptr;

PyObject* newException(py::module_& m, const char* name, PyObject* base, const char* doc) {
    const std::string qualified = std::string("mavrisk.") + name;
    PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, base, nullptr);
    if (!type) throw py::error_already_set();
    m.add_object(name, py::handle(type));
    return type;
}

void raiseWithField(PyObject* type, const std::string& message, const std::string& field) {
    py::object instance = py::reinterpret_borrow<py::object>(type)(message);
    instance.attr("field") = field;
    instance.attr("message") = message;
    PyErr_SetObject(type, instance.ptr());
}

// --- JSON <-> Python ----------------------------------------------------------------------------

py::object toPython(const json& j) {
    switch (j.type()) {
        case json::value_t::null:
            return py::none();
        case json::value_t::boolean:
            return py::bool_(j.get<bool>());
        case json::value_t::number_integer:
            return py::int_(j.get<std::int64_t>());
        case json::value_t::number_unsigned:
            return py::int_(j.get<std::uint64_t>());
        case json::value_t::number_float:
            return py::float_(j.get<double>());
        case json::value_t::string:
            return py::str(j.get_ref<const std::string&>());
        case json::value_t::array: {
            py::list out;
            for (const json& v : j) out.append(toPython(v));
            return out;
        }
        case json::value_t::object: {
            py::dict out;
            for (auto it = j.begin(); it != j.end(); ++it) out[py::str(it.key())] = toPython(it.value());
            return out;
        }
        default:
            return py::none();
    }
}

std::string typeName(py::handle h) { return py::str(py::type::handle_of(h).attr("__name__")); }

// Python values to JSON with the path of each value in errors: NaN and infinities are refused (a
// project file cannot hold them), as are keys that are not strings and objects JSON has no form for.
json toJson(py::handle value, const std::string& path) {
    const std::string where = path.empty() ? std::string("the value") : path;
    if (value.is_none()) return nullptr;
    if (py::isinstance<py::bool_>(value)) return value.cast<bool>();
    if (py::isinstance<py::int_>(value)) {
        try {
            return value.cast<std::int64_t>();
        } catch (const py::cast_error&) {
            throw ValidationError(path, "the integer " + std::string(py::str(value)) + " is out of range");
        }
    }
    if (py::isinstance<py::float_>(value)) {
        const double v = value.cast<double>();
        if (!std::isfinite(v)) throw ValidationError(path, "must be a finite number, got " + std::to_string(v));
        return v;
    }
    if (py::isinstance<py::str>(value)) return value.cast<std::string>();
    if (py::isinstance<py::dict>(value)) {
        json out = json::object();
        for (auto item : value.cast<py::dict>()) {
            if (!py::isinstance<py::str>(item.first))
                throw py::type_error(where + ": keys must be str, got " + typeName(item.first));
            const std::string key = item.first.cast<std::string>();
            out[key] = toJson(item.second, path.empty() ? key : path + "." + key);
        }
        return out;
    }
    if (py::isinstance<py::array>(value)) return toJson(value.attr("tolist")(), path);
    if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
        json out = json::array();
        std::size_t i = 0;
        for (auto item : value) {
            out.push_back(toJson(item, path + "[" + std::to_string(i) + "]"));
            ++i;
        }
        return out;
    }
    if (PyIndex_Check(value.ptr())) return toJson(py::reinterpret_steal<py::object>(PyNumber_Index(value.ptr())), path);
    if (py::hasattr(value, "dtype") && py::hasattr(value, "__float__"))  // numpy scalars
        return toJson(py::float_(py::reinterpret_borrow<py::object>(value)), path);
    throw py::type_error(where + ": " + typeName(value) +
                         " has no JSON form (use dict, list, str, int, float, bool, None)");
}

// --- Arguments ----------------------------------------------------------------------------------

std::string pathArgument(py::handle path, const char* argument) {
    if (py::isinstance<py::str>(path)) return path.cast<std::string>();
    if (py::hasattr(path, "__fspath__")) {
        py::object p = path.attr("__fspath__")();
        if (py::isinstance<py::str>(p)) return p.cast<std::string>();
    }
    throw py::type_error(std::string(argument) + " must be a str or os.PathLike, got " + typeName(path));
}

std::string stringArgument(py::handle value, const std::string& argument) {
    if (!py::isinstance<py::str>(value)) throw py::type_error(argument + " must be a str, got " + typeName(value));
    return value.cast<std::string>();
}

// A real number (int, float or a numpy scalar; not bool), finite.
double numberArgument(py::handle value, const std::string& argument) {
    if (py::isinstance<py::bool_>(value) || py::isinstance<py::str>(value) ||
        !(py::isinstance<py::int_>(value) || py::isinstance<py::float_>(value) || PyIndex_Check(value.ptr()) ||
          (py::hasattr(value, "dtype") && PyNumber_Check(value.ptr()))))
        throw py::type_error(argument + " must be a number, got " + typeName(value));
    const double v = PyFloat_AsDouble(value.ptr());
    if (v == -1.0 && PyErr_Occurred()) throw py::error_already_set();
    if (!std::isfinite(v)) throw ValidationError(argument, "must be a finite number, got " + std::to_string(v));
    return v;
}

// A whole number (int or a numpy integer; not bool).
long long intArgument(py::handle value, const std::string& argument) {
    if (py::isinstance<py::bool_>(value) || !PyIndex_Check(value.ptr()))
        throw py::type_error(argument + " must be an int, got " + typeName(value));
    const long long v = PyLong_AsLongLong(py::reinterpret_steal<py::object>(PyNumber_Index(value.ptr())).ptr());
    if (v == -1 && PyErr_Occurred()) {
        PyErr_Clear();
        throw ValidationError(argument, "is out of range");
    }
    return v;
}

// A str, or a sequence of str (each named argument[i] in errors).
std::vector<std::string> stringsArgument(py::handle value, const std::string& argument) {
    if (py::isinstance<py::str>(value)) return {value.cast<std::string>()};
    if (!py::isinstance<py::sequence>(value))
        throw py::type_error(argument + " must be a str or a sequence of str, got " + typeName(value));
    std::vector<std::string> out;
    for (auto item : value) out.push_back(stringArgument(item, argument + "[" + std::to_string(out.size()) + "]"));
    return out;
}

WrenchModel wrenchArgument(const std::string& value) { return parseWrenchModel(value, "wrench"); }

std::vector<FaultCase> faultListArgument(py::handle value, int rotors, const std::string& argument) {
    std::vector<FaultCase> out;
    if (py::isinstance<py::str>(value)) return parseFaultList(value.cast<std::string>(), rotors);
    if (!py::isinstance<py::sequence>(value))
        throw py::type_error(argument + " must be a str or a sequence of str, got " + typeName(value));
    std::size_t i = 0;
    for (auto item : value.cast<py::sequence>()) {
        if (!py::isinstance<py::str>(item))
            throw py::type_error(argument + "[" + std::to_string(i) + "] must be a str, got " + typeName(item));
        try {
            out.push_back(parseFaultSpec(item.cast<std::string>(), rotors));
        } catch (const ValidationError& e) {
            throw ValidationError(argument + "[" + std::to_string(i) + "]", e.what());
        }
        ++i;
    }
    return out;
}

// A numpy array of doubles of shape (rows, cols) (-1: any), refusing NaN, other shapes and
// non-numeric data with the argument named.
RowMatrix matrixArgument(py::handle value, const std::string& argument, Eigen::Index rows, Eigen::Index cols) {
    py::array arr;
    try {
        arr = py::array::ensure(value);
    } catch (...) {
    }
    if (!arr || py::isinstance<py::str>(value))
        throw py::type_error(argument + " must be an array of numbers, got " + typeName(value));
    const char kind = arr.dtype().kind();
    if (kind != 'f' && kind != 'i' && kind != 'u' && kind != 'b')
        throw py::type_error(argument + " must be an array of numbers, got dtype " + std::string(py::str(arr.dtype())));
    auto shapeText = [&] {
        std::string s = "(";
        for (py::ssize_t d = 0; d < arr.ndim(); ++d) s += (d ? ", " : "") + std::to_string(arr.shape(d));
        return s + (arr.ndim() == 1 ? ",)" : ")");
    };
    const std::string wanted = "(" + (rows < 0 ? std::string("k") : std::to_string(rows)) + ", " +
                               (cols < 0 ? std::string("n") : std::to_string(cols)) + ")";
    if (arr.ndim() != 2 || (rows >= 0 && arr.shape(0) != rows) || (cols >= 0 && arr.shape(1) != cols))
        throw ValidationError(argument, "must have shape " + wanted + ", got " + shapeText());
    auto d = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(arr);
    RowMatrix m = Eigen::Map<const RowMatrix>(d.data(), d.shape(0), d.shape(1));
    for (Eigen::Index i = 0; i < m.rows(); ++i)
        for (Eigen::Index j = 0; j < m.cols(); ++j)
            if (!std::isfinite(m(i, j)))
                throw ValidationError(argument + "[" + std::to_string(i) + "][" + std::to_string(j) + "]",
                                      "must be a finite number, got " + std::to_string(m(i, j)));
    return m;
}

Eigen::VectorXd vectorArgument(py::handle value, const std::string& argument, Eigen::Index size) {
    py::array arr;
    try {
        arr = py::array::ensure(value);
    } catch (...) {
    }
    if (!arr || arr.ndim() != 1)
        throw ValidationError(argument, "must be a sequence of " + std::to_string(size) + " numbers");
    return matrixArgument(arr.attr("reshape")(1, -1), argument, 1, size).row(0).transpose();
}

// --- Long calls: GIL released, progress, Ctrl-C ------------------------------------------------

// The sink of one long call. The job runs on the calling thread with the GIL released; whenever
// it reports or polls for cancel on that thread (parallelFor polls there every 50 ms while its
// workers run), at most every 20 ms the sink takes the GIL back, checks for signals
// (PyErr_CheckSignals: Ctrl-C raises KeyboardInterrupt) and hands the latest progress to the
// Python callback. A raised exception cancels the job through the core's cancellation and is
// raised once the job has stopped. Reports from worker threads are stored for the next hand-over.
class PythonProgress : public ProgressSink {
public:
    explicit PythonProgress(py::object callback)
        : callback_(std::move(callback)),
          owner_(std::this_thread::get_id()),
          lastPoll_(std::chrono::steady_clock::now()) {}

    void report(double fraction, std::string_view stage) override {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            fraction_ = fraction;
            stage_ = stage;
            fresh_ = true;
        }
        poll();
    }
    bool isCancelled() const override {
        poll();
        return cancelled_.load(std::memory_order_relaxed);
    }
    // With the GIL held, after the job: the exception a poll caught, if any.
    void rethrowFailure() {
        if (failure_) throw *failure_;
    }
    // With the GIL held, after the job: the last progress.
    void finish() {
        rethrowFailure();
        deliver();
    }

private:
    void poll() const {
        if (std::this_thread::get_id() != owner_ || cancelled_.load(std::memory_order_relaxed)) return;
        const auto now = std::chrono::steady_clock::now();
        if (now - lastPoll_ < std::chrono::milliseconds(20)) return;
        lastPoll_ = now;
        py::gil_scoped_acquire acquire;
        try {
            if (PyErr_CheckSignals() != 0) throw py::error_already_set();
            deliver();
        } catch (py::error_already_set& e) {
            failure_.emplace(std::move(e));
            cancelled_.store(true, std::memory_order_relaxed);
        }
    }
    void deliver() const {
        if (callback_.is_none()) return;
        double fraction = 0;
        std::string stage;
        {
            std::lock_guard<std::mutex> lock(mutex_);
            if (!fresh_) return;
            fresh_ = false;
            fraction = fraction_;
            stage = stage_;
        }
        callback_(fraction, stage);
    }

    py::object callback_;
    std::thread::id owner_;
    mutable std::chrono::steady_clock::time_point lastPoll_;
    mutable std::optional<py::error_already_set> failure_;
    mutable std::atomic<bool> cancelled_{false};
    mutable std::mutex mutex_;
    mutable double fraction_ = 0;
    mutable std::string stage_;
    mutable bool fresh_ = false;
};

// Runs job(sink) with the GIL released (PythonProgress above); `callback(fraction, stage)` or None.
template <class Job>
auto runLong(const py::object& callback, Job job) -> decltype(job(static_cast<ProgressSink*>(nullptr))) {
    using Result = decltype(job(static_cast<ProgressSink*>(nullptr)));
    if (!callback.is_none() && !PyCallable_Check(callback.ptr()))
        throw py::type_error("progress must be callable as progress(fraction, stage), got " + typeName(callback));
    PythonProgress sink(callback);
    std::optional<Result> result;
    try {
        py::gil_scoped_release release;
        result.emplace(job(&sink));
    } catch (...) {
        sink.rethrowFailure();  // the exception that cancelled it, before the engine's CancelledError
        throw;
    }
    sink.finish();
    return std::move(*result);
}

// --- Arrays -------------------------------------------------------------------------------------

template <class Rows, class Get>
py::array_t<double> stacked(const Rows& rows, Eigen::Index width, Get get) {
    py::array_t<double> out({static_cast<py::ssize_t>(rows.size()), static_cast<py::ssize_t>(width)});
    auto v = out.template mutable_unchecked<2>();
    py::ssize_t i = 0;
    for (const auto& r : rows) {
        const auto& x = get(r);  // a reference to the row's vector where the getter returns one: no copy
        const Eigen::Index n = std::min<Eigen::Index>(width, x.size());
        for (Eigen::Index j = 0; j < n; ++j) v(i, j) = x[j];
        for (Eigen::Index j = n; j < width; ++j) v(i, j) = NAN;
        ++i;
    }
    return out;
}

template <class T, class Rows, class Get>
py::array_t<T> column(const Rows& rows, Get get) {
    py::array_t<T> out(static_cast<py::ssize_t>(rows.size()));
    auto v = out.template mutable_unchecked<1>();
    py::ssize_t i = 0;
    for (const auto& r : rows) v(i++) = static_cast<T>(get(r));
    return out;
}

py::array strings(const std::vector<std::string>& values) {
    return py::module_::import("numpy").attr("array")(py::cast(values), "dtype"_a = "U");
}

// --- Airframe -----------------------------------------------------------------------------------

Spin spinArgument(const std::string& s, const std::string& field) {
    if (s == "CCW" || s == "ccw" || s == "P") return Spin::CCW;
    if (s == "CW" || s == "cw" || s == "N") return Spin::CW;
    throw ValidationError(field, "must be CW (N) or CCW (P), got '" + printableText(s) + "'");
}

// An edit of an airframe: applied to a copy, validated, then kept; a refused edit changes nothing.
template <class Edit>
void editAirframe(Airframe& airframe, Edit edit) {
    Airframe copy = airframe;
    edit(copy);
    validateAirframe(copy);
    airframe = std::move(copy);
}

template <class Get>
py::array_t<double> rotorColumn(const Airframe& a, Get get) {
    return column<double>(a.rotors, get);
}

template <class Set>
void setRotorColumn(Airframe& a, py::handle value, const std::string& name, Set set) {
    const Eigen::VectorXd v = vectorArgument(value, name, a.rotorCount());
    editAirframe(a, [&](Airframe& c) {
        for (int i = 0; i < c.rotorCount(); ++i) set(c.rotors[static_cast<std::size_t>(i)], v[i]);
    });
}

// A rotor as Python sees it: a value of its own (Rotor(...)), or a live view of rotor `index` of an
// airframe (airframe.rotors[i]), whose edits change that airframe, validated like every edit.
struct RotorHandle {
    Rotor own;
    py::object owner = py::none();  // the Airframe it views, or None
    int index = -1;

    Airframe& airframe() const {
        Airframe& a = owner.cast<Airframe&>();
        if (index >= a.rotorCount())
            throw py::index_error("rotor " + std::to_string(index + 1) + " is no longer part of its airframe (" +
                                  std::to_string(a.rotorCount()) + " rotors)");
        return a;
    }
    const Rotor& get() const {
        if (owner.is_none()) return own;
        return airframe().rotors[static_cast<std::size_t>(index)];
    }
    template <class Edit>
    void edit(Edit change) {
        if (owner.is_none()) {
            Rotor copy = own;
            change(copy);
            validateRotor(copy);
            own = copy;
            return;
        }
        editAirframe(airframe(), [&](Airframe& c) { change(c.rotors[static_cast<std::size_t>(index)]); });
    }
    // A rotor on its own is checked as the only rotor of a plausible airframe; the field is "rotor.X".
    static void validateRotor(const Rotor& r) {
        Airframe a;
        a.mass_kg = 1;
        a.inertia_kgm2 = Eigen::Vector3d::Ones();
        a.rotors = {r};
        try {
            validateAirframe(a);
        } catch (const ValidationError& e) {
            const std::string prefix = "airframe.rotors[0]";
            std::string field = e.field();
            if (field.rfind(prefix, 0) == 0) field = "rotor" + field.substr(prefix.size());
            const std::string message = e.what();
            const std::size_t colon = message.find(": ");
            throw ValidationError(field, colon == std::string::npos ? message : message.substr(colon + 2));
        }
    }
};

RotorHandle makeRotor(py::handle position, const std::string& spin, double b, double d, double omegaMax,
                      py::handle axis, double capacity) {
    RotorHandle h;
    h.own.position_m = vectorArgument(position, "position", 3);
    h.own.axis = axis.is_none() ? Eigen::Vector3d(0, 0, 1) : Eigen::Vector3d(vectorArgument(axis, "axis", 3));
    h.own.spin = spinArgument(spin, "spin");
    h.own.thrustCoefficient = b;
    h.own.dragCoefficient = d;
    h.own.omegaMax_radps = omegaMax;
    h.own.capacity = capacity;
    RotorHandle::validateRotor(h.own);
    return h;
}

std::vector<Rotor> rotorsArgument(py::handle value) {
    if (!py::isinstance<py::sequence>(value) || py::isinstance<py::str>(value))
        throw py::type_error("rotors must be a sequence of Rotor, got " + typeName(value));
    std::vector<Rotor> out;
    std::size_t i = 0;
    for (auto item : value) {
        if (!py::isinstance<RotorHandle>(item))
            throw py::type_error("rotors[" + std::to_string(i) + "] must be a Rotor, got " + typeName(item));
        out.push_back(item.cast<const RotorHandle&>().get());
        ++i;
    }
    return out;
}

py::tuple rotorViews(py::object airframe) {
    const Airframe& a = airframe.cast<const Airframe&>();
    py::tuple out(a.rotors.size());
    for (std::size_t i = 0; i < a.rotors.size(); ++i) {
        RotorHandle h;
        h.owner = airframe;
        h.index = static_cast<int>(i);
        out[i] = py::cast(std::move(h));
    }
    return out;
}

// --- Analysis -----------------------------------------------------------------------------------

ControllabilitySettings analysisSettings(const std::string& wrench) {
    ControllabilitySettings s;
    s.wrench = wrenchArgument(wrench);
    return s;
}

py::dict faultTableToPython(const Airframe& airframe, const FaultTable& table,
                            const ControllabilitySettings& settings) {
    const auto& c = table.cases;
    const bool sixD = table.wrench == WrenchModel::Full6D;
    std::vector<std::string> names, classes, paperClasses;
    for (const HoverAnalysis& h : c) {
        names.push_back(h.fault.name());
        classes.push_back(hoverClassName(h.hoverClass));
        paperClasses.push_back(hoverClassName(h.paperClass));
    }
    py::dict d;
    d["fault"] = strings(names);
    d["order"] = column<int>(c, [](const HoverAnalysis& h) { return h.fault.order(); });
    d["class"] = strings(classes);
    d["paper_class"] = strings(paperClasses);
    d["margin"] = column<double>(c, [](const HoverAnalysis& h) { return h.margin; });
    d["e_p"] = stacked(c, sixD ? 6 : 4, [&](const HoverAnalysis& h) -> Eigen::VectorXd {
        if (sixD) return h.ep6();
        return h.ep;
    });
    d["e_p_yaw_free"] = stacked(c, sixD ? 5 : 3, [&](const HoverAnalysis& h) -> Eigen::VectorXd {
        if (sixD) return h.epYawFree5();
        return h.epYawFree;
    });
    // The first weak direction (the nearest facet, or the one hover lies on); NaN when hover is not reachable.
    d["weak_direction"] = stacked(c, sixD ? 6 : 4, [&](const HoverAnalysis& h) -> Eigen::VectorXd {
        if (h.weakDirections.empty()) return Eigen::VectorXd::Constant(sixD ? 6 : 4, NAN);
        Eigen::VectorXd n(sixD ? 6 : 4);
        n.head<4>() = h.weakDirections.front().normal;
        if (sixD) n.tail<2>() = h.weakDirections.front().normalLateral;
        return n;
    });
    d["weak_slack"] = column<double>(
        c, [](const HoverAnalysis& h) { return h.weakDirections.empty() ? NAN : h.weakDirections.front().slack; });
    d["facets"] = column<int>(c, [](const HoverAnalysis& h) { return h.facets; });
    d["set_dimension"] = column<int>(c, [](const HoverAnalysis& h) { return h.setDimension; });
    d["converged"] = column<bool>(c, [](const HoverAnalysis& h) { return h.converged; });
    const Eigen::Index m = airframe.rotorCount();
    d["capacity"] = stacked(c, m, [](const HoverAnalysis& h) -> Eigen::VectorXd { return h.capacity; });
    d["omega"] = stacked(c, m, [](const HoverAnalysis& h) -> Eigen::VectorXd { return h.omegaSquared.cwiseSqrt(); });
    d["lateral_force"] = stacked(c, 2, [](const HoverAnalysis& h) -> Eigen::VectorXd { return h.lateralForce_N; });
    d["wrench"] = wrenchModelName(table.wrench);
    d["summary"] = toPython(summaryToJson(table.summary));
    d["actuation_matrix"] = toPython(
        faultTableToJson(airframe, FaultTable{{}, {}, table.wrench, table.tiltedAxes}, settings)["actuation_matrix"]);
    return d;
}

py::dict analyzeAirframe(const Airframe& airframe, py::object maxOrder, py::object faults, const std::string& wrench,
                         py::object progress) {
    validateAirframe(airframe);
    const ControllabilitySettings settings = analysisSettings(wrench);
    std::vector<FaultCase> cases;
    if (!faults.is_none()) {
        if (!maxOrder.is_none()) throw ValidationError("faults", "excludes max_order (give one of them)");
        cases = faultListArgument(faults, airframe.rotorCount(), "faults");
    } else {
        int k = std::min(2, airframe.rotorCount());
        if (!maxOrder.is_none()) {
            if (!py::isinstance<py::int_>(maxOrder) || py::isinstance<py::bool_>(maxOrder))
                throw py::type_error("max_order must be an int, got " + typeName(maxOrder));
            const long long v = maxOrder.cast<long long>();
            if (v < 0 || v > airframe.rotorCount())
                throw ValidationError("max_order", "must be between 0 and the rotor count " +
                                                       std::to_string(airframe.rotorCount()) + ", got " +
                                                       std::to_string(v));
            k = static_cast<int>(v);
        }
        cases = enumerateFaultCases(airframe.rotorCount(), k);
    }
    const FaultTable table =
        runLong(progress, [&](ProgressSink* sink) { return analyzeFaultTable(airframe, cases, settings, sink); });
    return faultTableToPython(airframe, table, settings);
}

// Each row of `capacities` is a capacity vector theta (it replaces the airframe's own capacities).
py::array_t<double> hoverMargins(const Airframe& airframe, py::handle capacities, const std::string& wrench,
                                 py::object progress) {
    // No validateAirframe here (the hot path of batch studies): every Airframe the module holds was
    // validated when it was made or edited.
    const ControllabilitySettings settings = analysisSettings(wrench);
    const RowMatrix theta = matrixArgument(capacities, "capacities", -1, airframe.rotorCount());
    std::vector<FaultCase> cases(static_cast<std::size_t>(theta.rows()));
    for (Eigen::Index i = 0; i < theta.rows(); ++i)
        for (Eigen::Index j = 0; j < theta.cols(); ++j) {
            const double t = theta(i, j);
            if (t < 0 || t > 1)
                throw ValidationError("capacities[" + std::to_string(i) + "][" + std::to_string(j) + "]",
                                      "must be a capacity in [0, 1], got " + std::to_string(t));
            if (t < 1) cases[static_cast<std::size_t>(i)].faults.push_back({static_cast<int>(j), t});
        }
    Airframe healthy = airframe;
    for (Rotor& r : healthy.rotors) r.capacity = 1;
    const FaultTable table =
        runLong(progress, [&](ProgressSink* sink) { return analyzeFaultTable(healthy, cases, settings, sink); });
    return column<double>(table.cases, [](const HoverAnalysis& h) { return h.margin; });
}

Eigen::VectorXd capacityArgument(const Airframe& airframe, py::object theta, py::object fault) {
    if (!theta.is_none() && !fault.is_none()) throw ValidationError("theta", "excludes fault (give one of them)");
    if (!fault.is_none()) {
        if (!py::isinstance<py::str>(fault)) throw py::type_error("fault must be a str, got " + typeName(fault));
        return parseFaultSpec(fault.cast<std::string>(), airframe.rotorCount()).capacity(airframe.capacities());
    }
    if (theta.is_none()) return airframe.capacities();
    const Eigen::VectorXd t = vectorArgument(theta, "theta", airframe.rotorCount());
    for (Eigen::Index j = 0; j < t.size(); ++j)
        if (t[j] < 0 || t[j] > 1)
            throw ValidationError("theta[" + std::to_string(j) + "]",
                                  "must be a capacity in [0, 1], got " + std::to_string(t[j]));
    return t;
}

// The corners sum_{i in S} g_i at which the active inequalities span the whole space: the vertices.
template <int D, class Set>
py::object zonotopeVertices(const Set& set, const std::vector<std::pair<Eigen::Matrix<double, D, 1>, double>>& rows) {
    const Eigen::Index k = set.generators.cols();
    if (k > 16) return py::none();
    double scale = 1;
    for (Eigen::Index i = 0; i < k; ++i) scale += set.generators.col(i).norm();
    const double tolerance = 1e-9 * scale;
    std::vector<Eigen::Matrix<double, D, 1>> vertices;
    for (std::uint32_t s = 0; s < (1u << k); ++s) {
        Eigen::Matrix<double, D, 1> p = Eigen::Matrix<double, D, 1>::Zero();
        for (Eigen::Index i = 0; i < k; ++i)
            if (s & (1u << i)) p += set.generators.col(i);
        Eigen::Matrix<double, Eigen::Dynamic, D> active(0, D);
        for (const auto& [normal, offset] : rows)
            if (offset - normal.dot(p) <= tolerance) {
                active.conservativeResize(active.rows() + 1, Eigen::NoChange);
                active.row(active.rows() - 1) = normal.transpose();
            }
        if (active.rows() < D) continue;
        Eigen::JacobiSVD<Eigen::MatrixXd> svd(active);
        svd.setThreshold(1e-8);
        if (svd.rank() == D) vertices.push_back(p);
    }
    return stacked(vertices, D, [](const Eigen::Matrix<double, D, 1>& v) -> Eigen::VectorXd { return v; });
}

py::dict hullOf(const Airframe& airframe, py::object theta, py::object fault, const std::string& wrench) {
    validateAirframe(airframe);
    const Eigen::VectorXd capacity = capacityArgument(airframe, theta, fault);
    py::dict d;
    d["wrench"] = wrenchModelName(wrenchArgument(wrench));
    if (wrenchArgument(wrench) == WrenchModel::Full6D) {
        const AdmissibleSet6 set = computeAdmissibleSet6(airframe, capacity);
        std::vector<std::pair<Eigen::Matrix<double, 6, 1>, double>> rows;
        for (const Facet6& f : set.hRepresentation()) rows.push_back({f.normal, f.offset});
        d["A"] = stacked(rows, 6, [](const auto& r) -> Eigen::VectorXd { return r.first; });
        d["b"] = column<double>(rows, [](const auto& r) { return r.second; });
        d["facets"] = set.facets.size();
        d["dimension"] = set.dimension;
        d["wrench_dimension"] = set.wrenchDimension();
        d["margin"] = set.signedDistance(hoverWrench6(airframe));
        d["vertices"] = zonotopeVertices<6>(set, rows);
        d["set"] = toPython(facetsToJson(set));
        return d;
    }
    const AdmissibleSet set = computeAdmissibleSet(airframe, capacity);
    std::vector<std::pair<Eigen::Matrix<double, 4, 1>, double>> rows;
    for (const Facet& f : set.hRepresentation()) rows.push_back({f.normal, f.offset});
    d["A"] = stacked(rows, 4, [](const auto& r) -> Eigen::VectorXd { return r.first; });
    d["b"] = column<double>(rows, [](const auto& r) { return r.second; });
    d["facets"] = set.facets.size();
    d["dimension"] = set.dimension;
    d["margin"] = set.signedDistance(hoverWrench(airframe));
    d["vertices"] = zonotopeVertices<4>(set, rows);
    d["set"] = toPython(facetsToJson(set));
    return d;
}

// --- Plans --------------------------------------------------------------------------------------

py::dict planArrays(const planning::PlannerRun& run) {
    const auto& s = run.plan.samples;
    py::dict d;
    d["planner"] = run.name;
    d["duration"] = run.plan.duration_s;
    d["t_min"] = run.tMin_s ? py::object(py::float_(*run.tMin_s)) : py::none();
    d["feasible"] = run.plan.feasible();
    d["passes_waypoints"] = run.plan.passesWaypoints;
    d["t"] = column<double>(s, [](const planning::PlanSample& p) { return p.t; });
    d["q"] = stacked(
        s, 4, [](const planning::PlanSample& p) -> const auto& { return p.flat.q; });
    d["dq"] = stacked(
        s, 4, [](const planning::PlanSample& p) -> const auto& { return p.flat.dq; });
    d["d2q"] = stacked(
        s, 4, [](const planning::PlanSample& p) -> const auto& { return p.flat.d2q; });
    d["d3q"] = stacked(
        s, 4, [](const planning::PlanSample& p) -> const auto& { return p.flat.d3q; });
    d["d4q"] = stacked(
        s, 4, [](const planning::PlanSample& p) -> const auto& { return p.flat.d4q; });
    d["wrench"] = stacked(
        s, 4, [](const planning::PlanSample& p) -> const auto& { return p.wrench; });
    d["linearised_wrench"] = stacked(
        s, 4, [](const planning::PlanSample& p) -> const auto& { return p.linearisedWrench; });
    d["exact_wrench"] = stacked(
        s, 4, [](const planning::PlanSample& p) -> const auto& { return p.exactWrench; });
    const std::size_t modes = run.readiness.empty() ? 0 : run.readiness.front().size();
    d["margins"] = stacked(run.readiness, static_cast<Eigen::Index>(modes), [](const std::vector<double>& r) {
        return Eigen::Map<const Eigen::VectorXd>(r.data(), static_cast<Eigen::Index>(r.size()));
    });
    d["violations"] = column<int>(run.violations, [](const planning::ViolationCount& v) { return v.pairs; });
    d["violated_samples"] = column<int>(run.violations, [](const planning::ViolationCount& v) { return v.samples; });
    return d;
}

planning::PlannerSet plannerSetArgument(py::handle planners) {
    if (planners.is_none()) return planning::kAllPlanners;
    const std::vector<std::string> names = stringsArgument(planners, "planners");
    planning::PlannerSet set;
    for (const std::string& n : names) {
        if (n == "all") return planning::kAllPlanners;
        if (n == "rip") continue;  // always planned
        if (n == "rcp")
            set.insert(planning::Planner::Rcp);
        else if (n == "rsp")
            set.insert(planning::Planner::Rsp);
        else if (n == "rsp-star")
            set.insert({planning::Planner::Rsp, planning::Planner::RspStar});
        else
            throw ValidationError("planners", "must be rip, rcp, rsp, rsp-star or all, got '" + printableText(n) + "'");
    }
    return set;
}

py::dict planOf(const Project& project, py::object planners, py::object wrenchModel, py::object modes,
                py::object fixedTime, bool bothModels, py::object progress) {
    PlanRequest request;
    request.planners = plannerSetArgument(planners);
    if (!modes.is_none()) request.modes = faultListArgument(modes, project.airframe.rotorCount(), "modes");
    if (!wrenchModel.is_none())
        request.wrenchModel = planning::parseWrenchModel(stringArgument(wrenchModel, "wrench_model"), "wrench_model");
    if (!fixedTime.is_none()) {
        const double t = numberArgument(fixedTime, "fixed_time");
        if (!(t >= planning::kMinMissionTime_s && t <= planning::kMaxMissionTime_s))
            throw ValidationError("fixed_time", "must be a time between 0.01 and 100000 s, got " + std::to_string(t));
        request.fixedTime_s = t;
    }
    request.bothModels = bothModels;
    PlanOutcome outcome = runLong(progress, [&](ProgressSink* sink) { return planProject(project, request, sink); });
    const planning::DesignResult& result = outcome.planned.design->result;
    planning::ReportOptions options;
    options.planners = request.planners;
    json summary = planning::designResultToJson(result, options);
    summary["project"] = project.name;
    if (outcome.otherModel) {
        const bool lin = result.wrenchModel == planning::WrenchModel::Linearised;
        summary["wrench_model_comparison"] = planning::wrenchModelComparisonToJson(lin ? result : *outcome.otherModel,
                                                                                   lin ? *outcome.otherModel : result);
    }
    py::dict d;
    d["result"] = toPython(summary);
    py::dict plans;
    for (const planning::PlannerRun& run : result.atComparison)
        if (planning::plannerSelected(run.name, request.planners)) plans[py::str(run.name)] = planArrays(run);
    d["plans"] = plans;
    py::dict minimumTimes;
    for (const planning::PlannerRun* run : planning::searchedRuns(result))
        minimumTimes[py::str(run->name)] = run->tMin_s ? py::object(py::float_(*run->tMin_s)) : py::none();
    d["minimum_times"] = minimumTimes;
    std::vector<std::string> modeNames;
    for (const planning::ModeInfo& m : result.modes) modeNames.push_back(m.name);
    d["modes"] = modeNames;
    d["comparison_time"] = result.comparisonTime_s;
    d["project"] = py::cast(std::move(outcome.planned));
    return d;
}

// --- Simulation ---------------------------------------------------------------------------------

py::dict simulationArrays(const sim::SimulationResult& r) {
    const auto& s = r.samples;
    using S = sim::SimulationSample;
    const Eigen::Index m = r.omegaMax_radps.size();
    auto bools = [&](auto get) {
        py::array_t<bool> out({static_cast<py::ssize_t>(s.size()), static_cast<py::ssize_t>(m)});
        auto v = out.mutable_unchecked<2>();
        for (std::size_t i = 0; i < s.size(); ++i) {
            const std::vector<bool>& b = get(s[i]);
            for (Eigen::Index j = 0; j < m; ++j)
                v(static_cast<py::ssize_t>(i), j) =
                    static_cast<std::size_t>(j) < b.size() && b[static_cast<std::size_t>(j)];
        }
        return out;
    };
    py::dict d;
    d["t"] = column<double>(s, [](const S& x) { return x.t_s; });
    d["reference_position"] = stacked(
        s, 3, [](const S& x) -> const auto& { return x.refPosition_m; });
    d["position"] = stacked(
        s, 3, [](const S& x) -> const auto& { return x.position_m; });
    d["position_error"] = stacked(
        s, 3, [](const S& x) -> const auto& { return x.positionError_m; });
    d["reference_euler"] = stacked(
        s, 3, [](const S& x) -> const auto& { return x.refEuler_rad; });
    d["euler"] = stacked(
        s, 3, [](const S& x) -> const auto& { return x.euler_rad; });
    d["velocity"] = stacked(
        s, 3, [](const S& x) -> const auto& { return x.worldVelocity_mps; });
    d["body_velocity"] = stacked(
        s, 3, [](const S& x) -> const auto& { return x.bodyVelocity_mps; });
    d["rates"] = stacked(
        s, 3, [](const S& x) -> const auto& { return x.rates_radps; });
    d["speed_command"] = stacked(
        s, m, [](const S& x) -> const auto& { return x.speedCommand_radps; });
    d["speed"] = stacked(
        s, m, [](const S& x) -> const auto& { return x.speed_radps; });
    d["theta_true"] = stacked(
        s, m, [](const S& x) -> const auto& { return x.thetaTrue; });
    d["theta_hat"] = stacked(
        s, m, [](const S& x) -> const auto& { return x.thetaHat; });
    d["saturated"] = bools([](const S& x) -> const std::vector<bool>& { return x.saturated; });
    d["detected"] = bools([](const S& x) -> const std::vector<bool>& { return x.detected; });
    d["demanded"] = stacked(
        s, 4, [](const S& x) -> const auto& { return x.demanded; });
    d["achieved"] = stacked(
        s, 4, [](const S& x) -> const auto& { return x.achieved; });
    d["wind"] = stacked(
        s, 3, [](const S& x) -> const auto& { return x.wind_mps; });
    d["air_velocity"] = stacked(
        s, 3, [](const S& x) -> const auto& { return x.airVelocity_mps; });
    d["aero_force"] = stacked(
        s, 3, [](const S& x) -> const auto& { return x.aeroForce_N; });
    d["aero_moment"] = stacked(
        s, 3, [](const S& x) -> const auto& { return x.aeroMoment_Nm; });
    return d;
}

py::dict simulateProject(const Project& project, py::object plan, py::object faults, bool worstFaultToo,
                         py::object duration, bool estimation, py::object allocation, py::object detection,
                         py::object progress) {
    validateAirframe(project.airframe);
    const sim::SimulationSetup setup = project.simulation.value_or(sim::SimulationSetup{});
    const bool havePlan = !plan.is_none();
    if (havePlan && !py::isinstance<py::str>(plan)) throw py::type_error("plan must be a str, got " + typeName(plan));
    if (worstFaultToo && !havePlan) throw ValidationError("worst_fault", "needs plan=NAME");
    const std::string planName = havePlan ? plan.cast<std::string>() : std::string();
    sim::SimulationSettings settings = havePlan ? planFlightSettings(project) : setup.settings;
    std::vector<sim::FaultEvent> events = setup.settings.faults;
    if (!faults.is_none()) {
        events.clear();
        const std::vector<std::string> specs = stringsArgument(faults, "faults");
        for (std::size_t i = 0; i < specs.size(); ++i) {
            const std::string field = "faults[" + std::to_string(i) + "]";
            try {
                for (const sim::FaultEvent& ev : sim::parseFaultEvents(specs[i], project.airframe.rotorCount(), field))
                    events.push_back(ev);
            } catch (const ValidationError& e) {
                if (e.field() == field) throw;
                throw ValidationError(field, e.what());
            }
        }
    }
    if (!estimation) {
        settings.estimation.enabled = false;
        // The plan default rls detects from the estimate: without one, the belief stays as it is.
        if (detection.is_none() && settings.detection.mode == sim::DetectionMode::Rls)
            settings.detection.mode = sim::DetectionMode::Estimate;
    }
    if (!detection.is_none())
        settings.detection =
            sim::parseDetection(stringArgument(detection, "detection"), "detection", settings.detection);
    if (!allocation.is_none())
        settings.allocation = sim::parseAllocationMethod(stringArgument(allocation, "allocation"), "allocation");
    if (!duration.is_none()) {
        const double t = numberArgument(duration, "duration");
        if (!(t > 0) || t > sim::kMaxDuration_s)
            throw ValidationError("duration",
                                  "must be a positive number of seconds, at most 3600, got " + std::to_string(t));
        settings.duration_s = t;
    }
    if (havePlan && !project.design) requirePlannerRunName(project, planName, "plan");

    struct Flown {
        sim::SimulationResult result;
        json planJson;
    };
    Flown flown = runLong(progress, [&](ProgressSink* sink) {
        Flown f;
        if (havePlan) {
            SubProgress designPart(sink, 0, project.design ? 0 : 0.9);
            const ProjectDesign design = ensureDesign(project, &designPart);
            const planning::PlannerRun& run = findPlan(design, planName, "plan");
            std::vector<sim::FaultEvent> all = events;
            std::optional<WorstFault> worst;
            if (worstFaultToo) {
                worst = worstFault(*design.design, run);
                if (!worst)
                    throw ValidationError("worst_fault", "the plan of " + planName + " has no readiness margins");
                for (const sim::FaultEvent& ev : worst->events()) all.push_back(ev);
            }
            const PlanFlight flight = planFlight(project, run, all, settings);
            SubProgress flightPart(sink, project.design ? 0 : 0.9, 1);
            f.result = flyPlan(project.airframe, flight, &flightPart);
            f.planJson = {{"planner", run.name}, {"duration", run.plan.duration_s}, {"source", design.source()}};
            if (worst)
                f.planJson["worst_fault"] = {
                    {"mode", worst->fault.fault.name()}, {"time", worst->fault.time_s}, {"margin", worst->margin}};
        } else {
            sim::SimulationSettings own = settings;
            own.faults = events;
            const std::unique_ptr<Trajectory> reference = sim::makeReference(setup.reference);
            sim::SimulationOptions options;
            options.errorSampleTimes_s = sim::referenceErrorSampleTimes(setup.reference);
            f.result = sim::runSimulation(project.airframe, *reference, own, options, sink);
        }
        return f;
    });
    json summary = sim::simulationSummaryJson(flown.result, setup.reference);
    if (havePlan) {
        summary["settings"].erase("reference");
        summary["plan"] = flown.planJson;
    }
    py::dict d = simulationArrays(flown.result);
    d["summary"] = toPython(summary);
    d["metrics"] = d["summary"]["metrics"];
    d["crashed"] = flown.result.crashed;
    d["crash_reason"] = sim::crashReasonName(flown.result.crashReason);
    d["crash_time"] = flown.result.crashed ? py::object(py::float_(flown.result.crashTime_s)) : py::none();
    d["crash_message"] = flown.result.crashMessage;
    d["omega_max"] = flown.result.omegaMax_radps;
    return d;
}

// --- Campaigns and the layout search ----------------------------------------------------------

py::dict campaignOf(const Project& project, py::object modes, py::object times, py::object samples, py::object seed,
                    py::object planners, py::object threads, py::object allocation, py::object progress) {
    campaign::CampaignSettings settings;
    const int rotors = project.airframe.rotorCount();
    auto count = [](py::handle v, const char* name) {
        const long long n = intArgument(v, name);
        if (n < 1 || n > campaign::kMaxCampaignCount)
            throw ValidationError(name, "must be a whole number from 1 to " +
                                            std::to_string(campaign::kMaxCampaignCount) + ", got " + std::to_string(n));
        return static_cast<int>(n);
    };
    if (!times.is_none() && !samples.is_none())
        throw ValidationError("samples", "excludes times (grid or Monte Carlo)");
    if (!times.is_none()) settings.times = count(times, "times");
    if (!samples.is_none()) {
        settings.samples = count(samples, "samples");
        settings.sampling = campaign::Sampling::MonteCarlo;
    }
    if (!seed.is_none()) {
        const long long v = intArgument(seed, "seed");
        if (v < 0) throw ValidationError("seed", "must be a whole number >= 0, got " + std::to_string(v));
        settings.seed = static_cast<std::uint64_t>(v);
    }
    if (!threads.is_none()) settings.threads = count(threads, "threads");
    if (!modes.is_none()) {
        settings.modes = faultListArgument(modes, rotors, "modes");
        for (std::size_t i = 0; i < settings.modes.size(); ++i)
            if (settings.modes[i].order() == 0)
                throw ValidationError("modes[" + std::to_string(i) + "]", "names no failed rotor");
    }
    if (!allocation.is_none())
        settings.allocation = sim::parseAllocationMethod(stringArgument(allocation, "allocation"), "allocation");
    if (settings.sampling == campaign::Sampling::MonteCarlo && project.planner)
        settings.rotorFailureProbability = project.planner->rotorFailureProbability;
    campaign::checkInputs(project, settings);
    std::vector<std::string> plannerNames;
    if (!planners.is_none()) {
        plannerNames = stringsArgument(planners, "planners");
        if (plannerNames == std::vector<std::string>{"all"}) plannerNames.clear();
    }
    struct Flown {
        campaign::CampaignResult result;
        json inputs;
        std::string source;
    };
    Flown flown = runLong(progress, [&](ProgressSink* sink) {
        SubProgress designPart(sink, 0, project.design ? 0 : 0.5);
        const ProjectDesign design = ensureDesign(project, &designPart);
        campaign::CampaignSettings s = settings;
        for (const std::string& name : plannerNames) s.planners.push_back(findPlan(design, name, "planners").name);
        SubProgress flightsPart(sink, project.design ? 0 : 0.5, 1);
        Flown f;
        f.result = campaign::runCampaign(project, *design.design, s, &flightsPart);
        f.inputs = campaign::campaignInputsJson(project, design.stored, f.result);
        f.source = design.source();
        return f;
    });
    const auto& fl = flown.result.flights;
    using F = campaign::FlightOutcome;
    std::vector<std::string> outcomes, crashReasons;
    for (const F& f : fl) {
        outcomes.push_back(campaign::outcomeName(f.outcome));
        crashReasons.push_back(f.crashReason);
    }
    py::dict flights;
    flights["index"] = column<std::int64_t>(fl, [](const F& f) { return static_cast<std::int64_t>(f.index); });
    flights["plan"] = column<int>(fl, [](const F& f) { return f.plan; });
    flights["mode"] = column<int>(fl, [](const F& f) { return f.mode; });
    flights["fault_time"] = column<double>(fl, [](const F& f) { return f.faultTime_s; });
    flights["outcome"] = strings(outcomes);
    flights["crash_reason"] = strings(crashReasons);
    flights["crash_time"] =
        column<double>(fl, [](const F& f) { return f.outcome == campaign::Outcome::Crashed ? f.crashTime_s : NAN; });
    flights["rms_error_after"] = column<double>(fl, [](const F& f) { return f.rmsErrorAfter_m; });
    flights["max_error_after"] = column<double>(fl, [](const F& f) { return f.maxErrorAfter_m; });
    flights["theta_settling"] = column<double>(fl, [](const F& f) { return f.thetaSettling_s.value_or(NAN); });
    flights["margin"] = column<double>(fl, [](const F& f) { return f.margin; });
    flights["noise_seed"] = column<std::uint64_t>(fl, [](const F& f) { return f.noiseSeed; });
    std::size_t widest = 0;
    for (const F& f : fl) widest = std::max(widest, f.capacities.size());
    flights["capacities"] = stacked(fl, static_cast<Eigen::Index>(widest), [](const F& f) {
        return Eigen::VectorXd(
            Eigen::Map<const Eigen::VectorXd>(f.capacities.data(), static_cast<Eigen::Index>(f.capacities.size())));
    });
    py::dict d;
    d["result"] = toPython(campaign::campaignToJson(flown.result, flown.inputs));
    d["flights"] = flights;
    std::vector<std::string> plans;
    for (const campaign::PlanSummary& p : flown.result.plans) plans.push_back(p.planner);
    d["plans"] = plans;
    d["modes"] = flown.result.modes;
    d["design_source"] = flown.source;
    return d;
}

std::vector<double> degreesArgument(py::handle v, const char* name) {
    if (py::isinstance<py::float_>(v) || py::isinstance<py::int_>(v)) return {numberArgument(v, name)};
    if (!py::isinstance<py::sequence>(v) || py::isinstance<py::str>(v))
        throw py::type_error(std::string(name) + " must be a number or a sequence of numbers, got " + typeName(v));
    std::vector<double> out;
    std::size_t i = 0;
    for (auto item : v) {
        const double x = numberArgument(item, std::string(name) + "[" + std::to_string(i) + "]");
        out.push_back(x);
        ++i;
    }
    return out;
}

py::dict searchOf(int rotors, py::object spins, py::handle armOffsets, py::handle cants, py::handle dihedrals,
                  int maxOrder, const std::string& wrench, py::object base, py::object armLength, py::object threads,
                  py::object progress) {
    search::SearchSettings settings;
    if (rotors < search::kMinRotors || rotors > search::kMaxRotors)
        throw ValidationError("rotors", "must be " + std::to_string(search::kMinRotors) + ".." +
                                            std::to_string(search::kMaxRotors) + ", got " + std::to_string(rotors));
    settings.rotorCount = rotors;
    if (spins.is_none() || (py::isinstance<py::str>(spins) && spins.cast<std::string>() == "all"))
        settings.spins = search::SpinSelection::All;
    else if (py::isinstance<py::str>(spins) && spins.cast<std::string>() == "balanced")
        settings.spins = search::SpinSelection::Balanced;
    else {
        settings.spins = search::SpinSelection::Given;
        settings.givenSpins = stringsArgument(spins, "spins");
    }
    settings.armOffsets_deg = degreesArgument(armOffsets, "arm_offsets");
    settings.cants_deg = degreesArgument(cants, "cants");
    settings.dihedrals_deg = degreesArgument(dihedrals, "dihedrals");
    settings.maxFaultOrder = maxOrder;
    settings.controllability.wrench = wrenchArgument(wrench);
    if (!threads.is_none())
        settings.threads = static_cast<int>(std::clamp(intArgument(threads, "threads"), -1LL, 1LL << 20));
    if (!base.is_none()) {
        if (!py::isinstance<Project>(base)) throw py::type_error("base must be a Project, got " + typeName(base));
        const Project& p = base.cast<const Project&>();
        settings.physics = search::physicalParametersFrom(p.airframe);
        if (!p.name.empty()) settings.physics.baseName = p.name;
    } else {
        settings.physics = search::defaultPhysicalParameters(rotors);
    }
    if (!armLength.is_none()) settings.physics.armLength_m = numberArgument(armLength, "arm_length");
    search::validateSearchSettings(settings);
    const search::SearchResult result =
        runLong(progress, [&](ProgressSink* sink) { return search::runLayoutSearch(settings, sink); });
    py::dict d;
    d["result"] = toPython(search::searchResultToJson(result));
    py::list ranked;
    for (std::size_t r = 1; r <= result.ranking.size(); ++r) {
        const search::LayoutCandidate& c = result.ranked(static_cast<int>(r));
        py::dict row;
        row["rank"] = c.rank;
        row["spins"] = c.spins;
        row["arm_offset"] = c.geometry.armOffset_deg;
        row["cant"] = c.geometry.cant_deg;
        row["dihedral"] = c.geometry.dihedral_deg;
        row["pareto"] = c.pareto;
        row["worst_single_margin"] = c.scores.worstSingleMargin;
        row["worst_single_fault"] = c.scores.worstSingleFault;
        row["mean_margin"] = c.scores.meanMargin;
        row["double_controllable_fraction"] = c.scores.doubleControllableFraction;
        row["double_stabilizable_fraction"] = c.scores.doubleStabilizableFraction;
        row["max_thrust"] = c.scores.maxThrust_N;
        row["airframe"] = search::candidateAirframe(result, c);
        ranked.append(row);
    }
    d["ranked"] = ranked;
    d["front_size"] = result.frontSize;
    return d;
}

}  // namespace

void bindCampaignAndSearch(py::module_& m) {
    m.def("campaign", &campaignOf, "project"_a, py::kw_only(), "modes"_a = py::none(), "times"_a = py::none(),
          "samples"_a = py::none(), "seed"_a = py::none(), "planners"_a = py::none(), "threads"_a = py::none(),
          "allocation"_a = py::none(), "progress"_a = py::none(),
          "A fault campaign as `mavrisk campaign`: a grid of `times` fault times per mode (default 50) or "
          "`samples` Monte Carlo flights per plan, on the plans of the project's design (run now when it stores "
          "none). Returns 'result' (the CLI's JSON), 'flights' (one array per field, one row per flight), "
          "'plans', 'modes' and 'design_source'.");
    m.def("search", &searchOf, "rotors"_a = 6, py::kw_only(), "spins"_a = py::none(), "arm_offsets"_a = 0.0,
          "cants"_a = 0.0, "dihedrals"_a = 0.0, "max_order"_a = 2, "wrench"_a = "4d", "base"_a = py::none(),
          "arm_length"_a = py::none(), "threads"_a = py::none(), "progress"_a = py::none(),
          "The layout search as `mavrisk search`: spin patterns ('all', 'balanced' or given strings of P and N) "
          "times the geometry grid (degrees), scored by the fault analysis up to max_order. Returns 'result' "
          "(the CLI's JSON), 'ranked' (best first, each with its scores and airframe) and 'front_size'.");
}

}  // namespace mavrisk::python

using namespace mavrisk;
using namespace mavrisk::python;

PYBIND11_MODULE(_mavrisk, m) {
    m.doc() = "MAV Risk Studio's engine: fault analysis, admissible sets, planners, flights, campaigns.";
    m.attr("__version__") = MAVRISK_VERSION;

    engineErrorType = newException(m, "Error", PyExc_RuntimeError, "An error of the engine.");
    validationErrorType =
        newException(m, "ValidationError", PyExc_ValueError,
                     "A value of a project, an argument or a setting is invalid. `field` names it "
                     "(e.g. 'airframe.rotors[2].omega_max'), `message` is the full one-line message.");
    fileErrorType = newException(m, "FileError", PyExc_OSError, "A file could not be read, parsed or written.");
    solverErrorType = newException(m, "SolverError", engineErrorType, "A numerical method did not reach its result.");
    cancelledErrorType = newException(m, "CancelledError", engineErrorType, "The job was cancelled.");
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const ValidationError& e) {
            raiseWithField(validationErrorType, e.what(), e.field());
        } catch (const FileError& e) {
            PyErr_SetString(fileErrorType, e.what());
        } catch (const SolverError& e) {
            PyErr_SetString(solverErrorType, e.what());
        } catch (const CancelledError& e) {
            PyErr_SetString(cancelledErrorType, e.what());
        } catch (const Error& e) {
            PyErr_SetString(engineErrorType, e.what());
        }
    });

    py::class_<RotorHandle>(m, "Rotor",
                            "One rotor: position [m] (body x forward, y left, z up), thrust axis, spin ('CW' or "
                            "'CCW'; 'N' and 'P' are accepted), b [N s^2/rad^2], d [N m s^2/rad^2], omega_max "
                            "[rad/s], capacity theta in [0, 1]. Rotor(...) is a value of its own; "
                            "airframe.rotors[i] is a live view of rotor i of that airframe, so assigning an "
                            "attribute edits the airframe (validated: a refused edit changes nothing).")
        .def(py::init(&makeRotor), "position"_a, "spin"_a, "b"_a, "d"_a, "omega_max"_a, "axis"_a = py::none(),
             "capacity"_a = 1.0, "A rotor of its own (not part of an airframe), validated.")
        .def_property(
            "position", [](const RotorHandle& r) -> Eigen::Vector3d { return r.get().position_m; },
            [](RotorHandle& r, py::handle v) {
                const Eigen::Vector3d p = vectorArgument(v, "position", 3);
                r.edit([&](Rotor& x) { x.position_m = p; });
            },
            "Position [m], body frame.")
        .def_property(
            "axis", [](const RotorHandle& r) -> Eigen::Vector3d { return r.get().axis; },
            [](RotorHandle& r, py::handle v) {
                const Eigen::Vector3d a = vectorArgument(v, "axis", 3);
                r.edit([&](Rotor& x) { x.axis = a; });
            },
            "Thrust axis (normalised by the model).")
        .def_property(
            "spin", [](const RotorHandle& r) { return std::string(spinName(r.get().spin)); },
            [](RotorHandle& r, const std::string& v) {
                const Spin s = spinArgument(v, "spin");
                r.edit([&](Rotor& x) { x.spin = s; });
            },
            "'CW' (N) or 'CCW' (P), seen from above.")
        .def_property(
            "b", [](const RotorHandle& r) { return r.get().thrustCoefficient; },
            [](RotorHandle& r, double v) { r.edit([&](Rotor& x) { x.thrustCoefficient = v; }); },
            "Thrust coefficient b [N s^2/rad^2].")
        .def_property(
            "d", [](const RotorHandle& r) { return r.get().dragCoefficient; },
            [](RotorHandle& r, double v) { r.edit([&](Rotor& x) { x.dragCoefficient = v; }); },
            "Drag coefficient d [N m s^2/rad^2].")
        .def_property(
            "omega_max", [](const RotorHandle& r) { return r.get().omegaMax_radps; },
            [](RotorHandle& r, double v) { r.edit([&](Rotor& x) { x.omegaMax_radps = v; }); }, "Speed limit [rad/s].")
        .def_property(
            "capacity", [](const RotorHandle& r) { return r.get().capacity; },
            [](RotorHandle& r, double v) { r.edit([&](Rotor& x) { x.capacity = v; }); },
            "Capacity theta in [0, 1] (1 healthy, 0 failed).")
        .def_property_readonly(
            "attached", [](const RotorHandle& r) { return !r.owner.is_none(); },
            "True for a view of an airframe's rotor.")
        .def(
            "copy",
            [](const RotorHandle& r) {
                RotorHandle c;
                c.own = r.get();
                return c;
            },
            "A rotor of its own with the same values.")
        .def("__eq__",
             [](const RotorHandle& a, py::handle b) {
                 return py::isinstance<RotorHandle>(b) && a.get() == b.cast<const RotorHandle&>().get();
             })
        .def("__repr__", [](const RotorHandle& h) {
            const Rotor& r = h.get();
            return "Rotor(position=[" + std::to_string(r.position_m.x()) + ", " + std::to_string(r.position_m.y()) +
                   ", " + std::to_string(r.position_m.z()) + "], spin='" + spinName(r.spin) +
                   "', omega_max=" + std::to_string(r.omegaMax_radps) + ", capacity=" + std::to_string(r.capacity) +
                   ")";
        });

    py::class_<Airframe>(m, "Airframe",
                         "The vehicle: mass, inertia, rotors. Every attribute is writable; an edit is validated "
                         "and refused (ValidationError naming the field) without changing anything. The per-rotor "
                         "arrays (positions, axes, b, d, omega_max, capacity) read and write all rotors at once.")
        .def(py::init([](const std::string& name, double mass, py::handle inertia, py::handle rotors, double gravity,
                         double rotorInertia) {
                 Airframe a;
                 a.name = name;
                 a.mass_kg = mass;
                 a.inertia_kgm2 = vectorArgument(inertia, "inertia", 3);
                 a.rotors = rotorsArgument(rotors);
                 a.gravity_mps2 = gravity;
                 a.rotorInertia_kgm2 = rotorInertia;
                 validateAirframe(a);
                 return a;
             }),
             "name"_a, "mass"_a, "inertia"_a, "rotors"_a, "gravity"_a = 9.81, "rotor_inertia"_a = 0.0)
        .def_static(
            "symmetric",
            [](int rotors, const std::string& spins, double armLength, double mass, const std::string& name) {
                SymmetricFrameSpec spec;
                spec.rotorCount = rotors;
                spec.spins = spins;
                spec.armLength_m = armLength;
                spec.mass_kg = mass;
                spec.name = name;
                if (static_cast<int>(spins.size()) != rotors)
                    throw ValidationError("spins", "needs one letter P or N per rotor (" + std::to_string(rotors) +
                                                       "), got '" + printableText(spins) + "'");
                for (char c : spins)
                    if (c != 'P' && c != 'N')
                        throw ValidationError("spins",
                                              "must be letters P (CCW) and N (CW), got '" + printableText(spins) + "'");
                Airframe a = makeSymmetricAirframe(spec);
                validateAirframe(a);
                return a;
            },
            "rotors"_a, "spins"_a, "arm_length"_a = 0.211, "mass"_a = 1.8, "name"_a = "",
            "The paper's symmetric planar frame (Sec. 2.3) with its rotor parameters: rotor k at 360 k / n "
            "degrees from +y towards +x, spins from a string of P (CCW) and N (CW).")
        .def_property(
            "name", [](const Airframe& a) { return a.name; },
            [](Airframe& a, const std::string& v) { editAirframe(a, [&](Airframe& c) { c.name = v; }); })
        .def_property(
            "mass", [](const Airframe& a) { return a.mass_kg; },
            [](Airframe& a, double v) { editAirframe(a, [&](Airframe& c) { c.mass_kg = v; }); }, "Mass [kg].")
        .def_property(
            "gravity", [](const Airframe& a) { return a.gravity_mps2; },
            [](Airframe& a, double v) { editAirframe(a, [&](Airframe& c) { c.gravity_mps2 = v; }); }, "[m/s^2]")
        .def_property(
            "inertia", [](const Airframe& a) { return a.inertia_kgm2; },
            [](Airframe& a, py::handle v) {
                const Eigen::Vector3d i = vectorArgument(v, "inertia", 3);
                editAirframe(a, [&](Airframe& c) { c.inertia_kgm2 = i; });
            },
            "diag(Ixx, Iyy, Izz) [kg m^2]")
        .def_property(
            "rotor_inertia", [](const Airframe& a) { return a.rotorInertia_kgm2; },
            [](Airframe& a, double v) { editAirframe(a, [&](Airframe& c) { c.rotorInertia_kgm2 = v; }); })
        .def_property(
            "rotors", [](py::object self) { return rotorViews(self); },
            [](Airframe& a, py::handle rotors) {
                const std::vector<Rotor> r = rotorsArgument(rotors);
                editAirframe(a, [&](Airframe& c) { c.rotors = r; });
            },
            "The rotors as a tuple of live views (airframe.rotors[2].omega_max = 900 edits the airframe); "
            "assign a sequence of Rotor to replace them all.")
        .def_property_readonly("rotor_count", &Airframe::rotorCount)
        .def_property(
            "positions",
            [](const Airframe& a) {
                return stacked(a.rotors, 3, [](const Rotor& r) -> Eigen::VectorXd { return r.position_m; });
            },
            [](Airframe& a, py::handle v) {
                const RowMatrix p = matrixArgument(v, "positions", a.rotorCount(), 3);
                editAirframe(a, [&](Airframe& c) {
                    for (int i = 0; i < c.rotorCount(); ++i)
                        c.rotors[static_cast<std::size_t>(i)].position_m = p.row(i);
                });
            },
            "(m, 3) rotor positions [m].")
        .def_property(
            "axes",
            [](const Airframe& a) {
                return stacked(a.rotors, 3, [](const Rotor& r) -> Eigen::VectorXd { return r.axis; });
            },
            [](Airframe& a, py::handle v) {
                const RowMatrix p = matrixArgument(v, "axes", a.rotorCount(), 3);
                editAirframe(a, [&](Airframe& c) {
                    for (int i = 0; i < c.rotorCount(); ++i) c.rotors[static_cast<std::size_t>(i)].axis = p.row(i);
                });
            },
            "(m, 3) thrust axes (normalised by the model).")
        .def_property(
            "spins",
            [](const Airframe& a) {
                std::vector<std::string> s;
                for (const Rotor& r : a.rotors) s.push_back(spinName(r.spin));
                return s;
            },
            [](Airframe& a, py::handle v) {
                std::vector<std::string> s;
                if (py::isinstance<py::str>(v)) {
                    for (char c : v.cast<std::string>()) s.push_back(std::string(1, c));
                } else {
                    s = stringsArgument(v, "spins");
                }
                if (static_cast<int>(s.size()) != a.rotorCount())
                    throw ValidationError(
                        "spins", "needs " + std::to_string(a.rotorCount()) + " spins, got " + std::to_string(s.size()));
                editAirframe(a, [&](Airframe& c) {
                    for (std::size_t i = 0; i < s.size(); ++i)
                        c.rotors[i].spin = spinArgument(s[i], "spins[" + std::to_string(i) + "]");
                });
            },
            "Spins: a list of 'CW'/'CCW', or a string of P (CCW) and N (CW) to set them.")
        .def_property(
            "b", [](const Airframe& a) { return rotorColumn(a, [](const Rotor& r) { return r.thrustCoefficient; }); },
            [](Airframe& a, py::handle v) {
                setRotorColumn(a, v, "b", [](Rotor& r, double x) { r.thrustCoefficient = x; });
            },
            "Thrust coefficients [N s^2/rad^2].")
        .def_property(
            "d", [](const Airframe& a) { return rotorColumn(a, [](const Rotor& r) { return r.dragCoefficient; }); },
            [](Airframe& a, py::handle v) {
                setRotorColumn(a, v, "d", [](Rotor& r, double x) { r.dragCoefficient = x; });
            },
            "Drag coefficients [N m s^2/rad^2].")
        .def_property(
            "omega_max",
            [](const Airframe& a) { return rotorColumn(a, [](const Rotor& r) { return r.omegaMax_radps; }); },
            [](Airframe& a, py::handle v) {
                setRotorColumn(a, v, "omega_max", [](Rotor& r, double x) { r.omegaMax_radps = x; });
            },
            "Speed limits [rad/s].")
        .def_property(
            "capacity", [](const Airframe& a) { return rotorColumn(a, [](const Rotor& r) { return r.capacity; }); },
            [](Airframe& a, py::handle v) {
                setRotorColumn(a, v, "capacity", [](Rotor& r, double x) { r.capacity = x; });
            },
            "Capacities theta in [0, 1] (1 healthy).")
        .def(
            "actuation_matrix",
            [](const Airframe& a, const std::string& wrench) -> Eigen::MatrixXd {
                validateAirframe(a);
                if (wrenchArgument(wrench) == WrenchModel::Full6D) return actuationMatrix6(a);
                return actuationMatrix(a);
            },
            "wrench"_a = "4d",
            "The actuation matrix of eq. (13): 4 x m (rows T, tau_x, tau_y, tau_z) from squared rotor speeds; "
            "6 x m with F_x, F_y for wrench='6d'.")
        .def(
            "hover_wrench", [](const Airframe& a) -> Eigen::Vector4d { return hoverWrench(a); },
            "u_ref = [m g, 0, 0, 0].")
        .def("copy", [](const Airframe& a) { return a; })
        .def("__copy__", [](const Airframe& a) { return a; })
        .def("__deepcopy__", [](const Airframe& a, py::handle) { return a; })
        .def("__eq__", [](const Airframe& a, const Airframe& b) { return a == b; })
        .def("__repr__", [](const Airframe& a) {
            return "Airframe('" + a.name + "', " + std::to_string(a.rotorCount()) +
                   " rotors, mass=" + std::to_string(a.mass_kg) + ")";
        });

    py::class_<Project>(m, "Project",
                        "A project file: airframe, mission, planner and simulation blocks, stored results.")
        .def_static(
            "load", [](py::handle path) { return loadProject(pathArgument(path, "path")); }, "path"_a,
            "Reads and validates a project file (FileError, ValidationError naming the field).")
        .def_static(
            "from_dict",
            [](py::handle d) {
                if (!py::isinstance<py::dict>(d)) throw py::type_error("d must be a dict, got " + typeName(d));
                return projectFromJsonText(toJson(d, "").dump(), "project dict");
            },
            "d"_a, "A project from the dict of its JSON file (as to_dict() returns), validated.")
        .def_static(
            "preset",
            [](const std::string& id) {
                const Preset* p = findPreset(id);
                if (!p) {
                    std::string ids;
                    for (const Preset& q : paperPresets()) ids += (ids.empty() ? "" : ", ") + q.id;
                    throw ValidationError("id", "no preset '" + printableText(id) + "' (presets: " + ids + ")");
                }
                return projectFromPreset(*p);
            },
            "id"_a, "One of the paper's five airframes as a project ('octo-ppnnppnn', ...).")
        .def(
            "to_dict", [](const Project& p) { return toPython(json::parse(projectToJsonText(p))); },
            "The project as the dict of its JSON file.")
        .def(
            "save", [](const Project& p, py::handle path) { saveProject(p, pathArgument(path, "path")); }, "path"_a,
            "Writes the project file atomically.")
        .def_readwrite("name", &Project::name)
        .def_property(
            "airframe", [](Project& p) -> Airframe& { return p.airframe; },
            [](Project& p, const Airframe& a) {
                validateAirframe(a);
                p.airframe = a;
            },
            py::return_value_policy::reference_internal, "The project's airframe (edits change the project).")
        .def_property_readonly(
            "wrench", [](const Project& p) { return std::string(wrenchModelName(projectWrenchModel(p))); },
            "The wrench model of its analysis block: '4d' or '6d'.")
        .def_property_readonly(
            "has_design", [](const Project& p) { return static_cast<bool>(p.design); }, "It stores a design.")
        .def_property_readonly("design_is_current", &designIsCurrent,
                               "Its stored design was computed from its present inputs.")
        .def("copy", [](const Project& p) { return p; })
        .def("__copy__", [](const Project& p) { return p; })
        .def("__deepcopy__", [](const Project& p, py::handle) { return p; })
        .def("__repr__", [](const Project& p) {
            return "Project('" + p.name + "', " + std::to_string(p.airframe.rotorCount()) + " rotors)";
        });

    m.def(
        "analyze",
        [](const Airframe& a, py::object maxOrder, py::object faults, const std::string& wrench, py::object progress) {
            return analyzeAirframe(a, maxOrder, faults, wrench, progress);
        },
        "airframe"_a, "max_order"_a = py::none(), "faults"_a = py::none(), "wrench"_a = "4d", py::kw_only(),
        "progress"_a = py::none(),
        "Controllability of hover for the healthy case and every fault case up to max_order (default 2) or the "
        "given faults ('M16', '3:0.4', ...): a dict of arrays, one row per case (fault, order, class, "
        "paper_class, margin, e_p, e_p_yaw_free, weak_direction, weak_slack, facets, set_dimension, capacity, "
        "omega, lateral_force, converged), the summary per order and the actuation matrix.");
    m.def(
        "analyze",
        [](const Project& p, py::object maxOrder, py::object faults, py::object wrench, py::object progress) {
            const std::string w = wrench.is_none() ? std::string(wrenchModelName(projectWrenchModel(p)))
                                                   : stringArgument(wrench, "wrench");
            return analyzeAirframe(p.airframe, maxOrder, faults, w, progress);
        },
        "project"_a, "max_order"_a = py::none(), "faults"_a = py::none(), "wrench"_a = py::none(), py::kw_only(),
        "progress"_a = py::none(), "The same on a project's airframe (wrench default: the project's).");
    m.def("margins", &hoverMargins, "airframe"_a, "capacities"_a, "wrench"_a = "4d", py::kw_only(),
          "progress"_a = py::none(),
          "Hover margins for k capacity vectors in one call: capacities is a (k, m) array, each row the theta of "
          "every rotor (it replaces the airframe's own); returns k margins (analyze's margin: > 0 controllable, "
          "< 0 minus the distance of hover to the set).");
    m.def("hull", &hullOf, "airframe"_a, "theta"_a = py::none(), py::kw_only(), "fault"_a = py::none(),
          "wrench"_a = "4d",
          "The admissible set A diag(theta) [0, omega_max^2]^m: A, b of its H-representation A u <= b (unit "
          "normals; equalities as opposite pairs), its vertices (None beyond 16 rotors), dimension, facet count, "
          "the hover margin and the facets as the CLI's hull JSON ('set'). theta or fault ('M16') choose the case.");
    m.def("plan", &planOf, "project"_a, py::kw_only(), "planners"_a = py::none(), "wrench_model"_a = py::none(),
          "modes"_a = py::none(), "fixed_time"_a = py::none(), "both_models"_a = false, "progress"_a = py::none(),
          "The design procedure (a)-(f) as `mavrisk plan`: 'result' (the CLI's JSON), 'plans' (per comparison run: "
          "t, q and its derivatives, wrench, margins [sample, mode], violations), 'minimum_times', 'modes', "
          "'comparison_time' and 'project' (the project with the design stored).");
    m.def("simulate", &simulateProject, "project"_a, py::kw_only(), "plan"_a = py::none(), "faults"_a = py::none(),
          "worst_fault"_a = false, "duration"_a = py::none(), "estimation"_a = true, "allocation"_a = py::none(),
          "detection"_a = py::none(), "progress"_a = py::none(),
          "A closed-loop flight as `mavrisk simulate`: the project's simulation block, or plan=NAME of its design "
          "(run now when it stores none); faults replace the block's ('M3@8.5', '3:0.4@5'). Returns the time "
          "series as arrays (t, position, reference_position, euler, speed, theta_hat, ...), 'summary' (the "
          "CLI's JSON) and the crash fields.");
    bindCampaignAndSearch(m);
}
