#include "core/exchange/ardupilot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <sstream>

#include "core/analysis/actuation.h"

namespace mavrisk::exchange {

void normaliseLikeArduPilot(std::vector<MotorFactors>& motors) {
    double roll = 0, pitch = 0, yaw = 0, throttle = 0;
    for (const MotorFactors& m : motors) {
        roll = std::max(roll, std::abs(m.roll));
        pitch = std::max(pitch, std::abs(m.pitch));
        yaw = std::max(yaw, std::abs(m.yaw));
        throttle = std::max(throttle, std::max(0.0, m.throttle));
    }
    for (MotorFactors& m : motors) {
        if (roll != 0) m.roll = 0.5 * m.roll / roll;
        if (pitch != 0) m.pitch = 0.5 * m.pitch / pitch;
        if (yaw != 0) m.yaw = 0.5 * m.yaw / yaw;
        if (throttle != 0) m.throttle = std::max(0.0, m.throttle / throttle);
    }
}

std::vector<int> ardupilotMotorRotors(const Airframe& airframe) {
    std::vector<int> rotors;
    for (int i = 0; i < airframe.rotorCount(); ++i)
        if (airframe.rotors[i].axis.normalized().z() > 0.5) rotors.push_back(i);
    return rotors;
}

std::vector<MotorFactors> ardupilotFactors(const Airframe& airframe) {
    validateAirframe(airframe);
    const ActuationMatrix A = actuationMatrix(airframe);
    const std::vector<int> rotors = ardupilotMotorRotors(airframe);
    if (rotors.empty())
        throw ValidationError("airframe.rotors", "no rotor thrusts upwards: ArduPilot's throttle factors need one");
    std::vector<MotorFactors> motors(rotors.size());
    for (std::size_t k = 0; k < rotors.size(); ++k) {
        const int i = rotors[k];
        motors[k] = {A(1, i), -A(2, i), -A(3, i), A(0, i), static_cast<int>(k) + 1};  // FLU torques -> FRD
    }
    normaliseLikeArduPilot(motors);
    return motors;
}

namespace {

// 15 significant digits (ArduPilot keeps 32-bit floats, about 7); below 1e-12 is rounding of
// sin/cos in the positions (cos 90 deg = 6e-17) and is written as 0.
std::string factorText(double v) {
    if (std::abs(v) < 1e-12) return "0";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.15g", v);
    return buf;
}

}  // namespace

std::string exportArdupilot(const Airframe& airframe) {
    const std::vector<MotorFactors> motors = ardupilotFactors(airframe);
    std::ostringstream out;
    out << "-- ArduPilot scripting motor matrix of '" << commentText(airframe.name)
        << "', written by MAV Risk Studio.\n"
        << "-- Use with FRAME_CLASS = 15 (Scripting Matrix): copy to the APM/scripts folder, SCR_ENABLE = 1.\n"
        << "-- Factors as AP_MotorsMatrix::normalise_rpy_factors leaves them (largest |roll|, |pitch|, |yaw|\n"
        << "-- 0.5, largest throttle 1): roll = tau_x, pitch = -tau_y, yaw = -tau_z, throttle = T of the\n"
        << "-- project's actuation matrix (x forward, y left, z up), i.e. FRD torques; yaw > 0: CCW rotor.\n"
        << "-- add_motor_raw(motor, roll, pitch, yaw, testing_order).\n";
    const std::vector<int> rotors = ardupilotMotorRotors(airframe);
    if (static_cast<int>(rotors.size()) == airframe.rotorCount()) {
        out << "-- Motor n is the project's rotor n+1 (M(n+1)).\n";
    } else {
        for (std::size_t k = 0; k < rotors.size(); ++k)
            out << "-- Motor " << k << " is the project's M" << rotors[k] + 1 << ".\n";
        for (int i = 0; i < airframe.rotorCount(); ++i)
            if (std::find(rotors.begin(), rotors.end(), i) == rotors.end())
                out << "-- M" << i + 1
                    << " is left out: its thrust axis is more than 60 degrees from up (a forward motor, set up as "
                       "its own output).\n";
    }
    for (std::size_t i = 0; i < motors.size(); ++i) {
        const MotorFactors& m = motors[i];
        out << "MotorsMatrix:add_motor_raw(" << i << ", " << factorText(m.roll) << ", " << factorText(m.pitch) << ", "
            << factorText(m.yaw) << ", " << m.testingOrder << ")\n";
    }
    for (std::size_t i = 0; i < motors.size(); ++i)
        if (motors[i].throttle != 1)
            out << "MotorsMatrix:set_throttle_factor(" << i << ", " << factorText(motors[i].throttle) << ")\n";
    out << "assert(MotorsMatrix:init(" << motors.size() << "), \"Failed to init MotorsMatrix\")\n"
        << "motors:set_frame_string(" << luaStringLiteral(airframe.name) << ")\n";
    return out.str();
}

namespace {

// The part of Lua a motor-matrix script is written in (ArduPilot's scripting examples): numbers,
// `local` and global number variables, + - * / % ^ and parentheses, math.cos/sin/rad/deg/sqrt/abs/pi,
// numeric `for` loops, functions with number parameters, the MotorsMatrix calls, and `--` / `--[[ ]]`
// comments anywhere. Anything else (if, while, tables, strings other than messages) is refused
// with its line: what the import does not run it cannot read.
struct LuaToken {
    enum Kind { Number, Name, String, Symbol, End } kind = End;
    std::string text;  // the name, the symbol, or a string's decoded value
    double number = 0;
    int line = 0;
};

std::vector<LuaToken> luaTokens(const std::string& s, const std::string& source) {
    std::vector<LuaToken> out;
    int line = 1;
    std::size_t i = 0;
    // A long bracket [[...]] or [==[...]==] starting at i; returns its end or npos.
    auto longBracketEnd = [&](std::size_t at) -> std::size_t {
        if (at >= s.size() || s[at] != '[') return std::string::npos;
        std::size_t k = at + 1, level = 0;
        while (k < s.size() && s[k] == '=') ++k, ++level;
        if (k >= s.size() || s[k] != '[') return std::string::npos;
        const std::string close = "]" + std::string(level, '=') + "]";
        const std::size_t e = s.find(close, k + 1);
        return e == std::string::npos ? e : e + close.size();
    };
    while (i < s.size()) {
        const char c = s[i];
        if (c == '\n') {
            ++line, ++i;
        } else if (std::isspace(static_cast<unsigned char>(c))) {
            ++i;
        } else if (c == '-' && i + 1 < s.size() && s[i + 1] == '-') {
            const std::size_t e = longBracketEnd(i + 2);
            const std::size_t afterEquals = s.find_first_not_of('=', i + 3);
            if (e == std::string::npos && i + 2 < s.size() && s[i + 2] == '[' && afterEquals < s.size() &&
                s[afterEquals] == '[')
                failAt(source, line, "--[[", "the block comment is not closed");
            const std::size_t stop = e != std::string::npos ? e : s.find('\n', i);
            const std::size_t to = stop == std::string::npos ? s.size() : stop;
            line += static_cast<int>(std::count(s.begin() + i, s.begin() + to, '\n'));
            i = to;
        } else if (std::isdigit(static_cast<unsigned char>(c)) ||
                   (c == '.' && i + 1 < s.size() && std::isdigit(static_cast<unsigned char>(s[i + 1])))) {
            std::size_t e = i;
            while (e < s.size() && (std::isalnum(static_cast<unsigned char>(s[e])) || s[e] == '.' ||
                                    ((s[e] == '-' || s[e] == '+') && (s[e - 1] == 'e' || s[e - 1] == 'E'))))
                ++e;
            LuaToken t{LuaToken::Number, s.substr(i, e - i), 0, line};
            if (!parseNumber(t.text, t.number))
                failAt(source, line, printableText(t.text), "is not a number the import reads");
            out.push_back(t);
            i = e;
        } else if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
            std::size_t e = i;
            while (e < s.size() && (std::isalnum(static_cast<unsigned char>(s[e])) || s[e] == '_')) ++e;
            out.push_back({LuaToken::Name, s.substr(i, e - i), 0, line});
            i = e;
        } else if (c == '"' || c == '\'') {
            std::string value;
            std::size_t k = i + 1;
            for (; k < s.size() && s[k] != c; ++k) {
                if (s[k] == '\n') failAt(source, line, "string", "is not closed on its line");
                if (s[k] != '\\' || k + 1 >= s.size()) {
                    value += s[k];
                    continue;
                }
                const char e = s[++k];
                if (std::isdigit(static_cast<unsigned char>(e))) {  // \ddd
                    int code = 0, digits = 0;
                    for (; digits < 3 && k < s.size() && std::isdigit(static_cast<unsigned char>(s[k])); ++digits)
                        code = 10 * code + (s[k++] - '0');
                    --k;
                    if (code > 255)
                        failAt(source, line, "string", "has an escape \\" + std::to_string(code) + " above 255");
                    value += static_cast<char>(code);
                } else if (e == 'x' && k + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[k + 1])) &&
                           std::isxdigit(static_cast<unsigned char>(s[k + 2]))) {
                    value += static_cast<char>(std::stoi(s.substr(k + 1, 2), nullptr, 16));
                    k += 2;
                } else {
                    const std::string from = "abfnrtv\\\"'\n", to = "\a\b\f\n\r\t\v\\\"'\n";
                    const auto at = from.find(e);
                    if (at == std::string::npos)
                        failAt(source, line, "string", std::string("has an escape the import does not read: \\") + e);
                    if (e == '\n') ++line;
                    value += to[at];
                }
            }
            if (k >= s.size()) failAt(source, line, "string", "is not closed");
            out.push_back({LuaToken::String, value, 0, line});
            i = k + 1;
        } else {
            const char* const two[] = {"==", "~=", "<=", ">=", "..", "::"};
            std::string sym(1, c);
            for (const char* t : two)
                if (s.compare(i, 2, t) == 0) sym = t;
            if (sym == "[" && longBracketEnd(i) != std::string::npos)
                failAt(source, line, "[[", "long strings are not read");
            out.push_back({LuaToken::Symbol, sym, 0, line});
            i += sym.size();
        }
    }
    out.push_back({LuaToken::End, "end of file", 0, line});
    return out;
}

// What the script defines: the motors as added, init's count, the frame name.
struct MotorScript {
    std::map<int, MotorFactors> motors;
    std::map<int, int> addedOn;
    int initCount = -1, initLine = 0;
    std::string frameName;
    bool frameNameRead = false;
    int frameNameLine = 0;
};

class MotorScriptReader {
public:
    MotorScriptReader(std::vector<LuaToken> tokens, std::string source)
        : t_(std::move(tokens)), source_(std::move(source)) {}

    MotorScript run() {
        scopes_.emplace_back();
        block(0, t_.size() - 1);
        return script_;
    }

private:
    struct Function {
        std::vector<std::string> params;
        std::size_t body = 0, end = 0;  // tokens [body, end) ; t_[end] is its `end`
    };
    using Scope = std::map<std::string, double>;

    [[noreturn]] void fail(std::size_t at, const std::string& what, const std::string& why) const {
        failAt(source_, t_[at].line, printableText(what), why);
    }
    bool is(std::size_t at, const char* text) const {
        return t_[at].kind != LuaToken::String && t_[at].kind != LuaToken::End && t_[at].text == text;
    }
    std::size_t expect(std::size_t at, const char* text, const std::string& after) const {
        if (!is(at, text)) fail(at, t_[at].text, "expected '" + std::string(text) + "' " + after);
        return at + 1;
    }
    void step(std::size_t at) {
        if (++steps_ > 1000000) fail(at, t_[at].text, "the script runs too long for an airframe definition");
    }

    // The `end` closing the block that starts at `at` (after its `do` or parameter list); `opener`
    // (the `for` or `function`) is named when there is none.
    std::size_t matchingEnd(std::size_t opener, std::size_t at, std::size_t limit) const {
        int depth = 1;
        for (std::size_t k = at; k < limit; ++k) {
            if (t_[k].kind != LuaToken::Name) continue;
            if (t_[k].text == "do" || t_[k].text == "function") ++depth;
            if (t_[k].text == "end" && --depth == 0) return k;
        }
        fail(opener, t_[opener].text, "has no matching 'end'");
    }

    double* variable(const std::string& name) {
        for (auto s = scopes_.rbegin(); s != scopes_.rend(); ++s)
            if (const auto it = s->find(name); it != s->end()) return &it->second;
        return nullptr;
    }

    void block(std::size_t at, std::size_t end) {
        while (at < end) at = statement(at, end);
    }

    std::size_t statement(std::size_t at, std::size_t end) {
        step(at);
        const LuaToken& tk = t_[at];
        if (is(at, ";")) return at + 1;
        if (tk.kind != LuaToken::Name)
            fail(at, tk.text,
                 "a statement cannot start here (the import reads assignments, for loops, functions "
                 "and calls)");
        if (tk.text == "local" && is(at + 1, "function")) return functionDefinition(at + 2, end);
        if (tk.text == "function") return functionDefinition(at + 1, end);
        if (tk.text == "local") return assignment(at + 1, true);
        if (tk.text == "for") return forLoop(at, end);
        if (is(at + 1, "=") || is(at + 1, ",")) return assignment(at, false);
        for (const char* keyword : {"if", "while", "repeat", "return", "goto", "break"})
            if (tk.text == keyword)
                fail(at, tk.text,
                     std::string("'") + keyword +
                         "' is not read (the import reads assignments, for loops, functions and calls)");
        return call(at);
    }

    // NAME {, NAME} = EXPR {, EXPR}: numbers only; `local` declares the names in the current scope.
    std::size_t assignment(std::size_t at, bool local) {
        std::vector<std::string> names;
        std::size_t k = at;
        for (;;) {
            if (t_[k].kind != LuaToken::Name) fail(k, t_[k].text, "expected a name");
            names.push_back(t_[k++].text);
            if (!is(k, ",")) break;
            ++k;
        }
        k = expect(k, "=", "(a variable is read as a number)");
        std::vector<double> values;
        for (;;) {
            values.push_back(expression(k, names[std::min(values.size(), names.size() - 1)]));
            if (!is(k, ",")) break;
            ++k;
        }
        if (values.size() != names.size())
            fail(at, names.front(),
                 std::to_string(names.size()) + " names take " + std::to_string(values.size()) +
                     " values (each name needs its number)");
        for (std::size_t v = 0; v < names.size(); ++v) {
            double* existing = local ? nullptr : variable(names[v]);
            if (existing)
                *existing = values[v];
            else
                (local ? scopes_.back() : scopes_.front())[names[v]] = values[v];
        }
        return k;
    }

    std::size_t functionDefinition(std::size_t at, std::size_t end) {
        if (t_[at].kind != LuaToken::Name) fail(at, t_[at].text, "expected a function name");
        const std::string name = t_[at].text;
        Function f;
        std::size_t k = expect(at + 1, "(", "after the function name");
        while (!is(k, ")")) {
            if (t_[k].kind != LuaToken::Name) fail(k, t_[k].text, "expected a parameter name");
            f.params.push_back(t_[k++].text);
            if (is(k, ",")) ++k;
        }
        f.body = k + 1;
        f.end = matchingEnd(at - 1, f.body, end);
        functions_[name] = f;
        return f.end + 1;
    }

    std::size_t forLoop(std::size_t at, std::size_t end) {
        if (t_[at + 1].kind != LuaToken::Name || !is(at + 2, "="))
            fail(at, "for", "only numeric loops 'for NAME = FIRST, LAST[, STEP] do ... end' are read");
        const std::string name = t_[at + 1].text;
        std::size_t k = at + 3;
        const double first = expression(k, "for " + name);
        k = expect(k, ",", "in the for loop");
        const double last = expression(k, "for " + name);
        double stepBy = 1;
        if (is(k, ",")) stepBy = expression(++k, "for " + name);
        if (stepBy == 0) fail(at, "for " + name, "the step is 0");
        k = expect(k, "do", "in the for loop");
        const std::size_t stop = matchingEnd(at, k, end);
        for (double v = first; stepBy > 0 ? v <= last : v >= last; v += stepBy) {
            step(at);
            scopes_.push_back({{name, v}});
            block(k, stop);
            scopes_.pop_back();
        }
        return stop + 1;
    }

    // Top-level comma-separated arguments of the call whose '(' is at `open`: token ranges.
    std::vector<std::pair<std::size_t, std::size_t>> arguments(std::size_t open, std::size_t& close) const {
        std::vector<std::pair<std::size_t, std::size_t>> args;
        int depth = 0;
        std::size_t begin = open + 1;
        for (std::size_t k = open + 1;; ++k) {
            if (t_[k].kind == LuaToken::End) fail(open, t_[open - 1].text, "has no closing ')'");
            if (t_[k].kind != LuaToken::Symbol) continue;
            if (t_[k].text == "(") ++depth;
            if (t_[k].text == ")" && depth-- == 0) {
                if (k > begin) args.push_back({begin, k});
                close = k;
                return args;
            }
            if (t_[k].text == "," && depth == 0) {
                args.push_back({begin, k});
                begin = k + 1;
            }
        }
    }

    double argument(const std::pair<std::size_t, std::size_t>& range, const std::string& label) {
        std::size_t k = range.first;
        const double v = expression(k, label);
        if (k != range.second) fail(k, label, "'" + t_[k].text + "' after the value is not read");
        return v;
    }

    // NAME(args), OBJECT:METHOD(args) or assert(MotorsMatrix:init(N), "message"); returns the next token.
    std::size_t call(std::size_t at) {
        std::string callee = t_[at].text;
        std::size_t k = at + 1;
        if (is(k, ":") && t_[k + 1].kind == LuaToken::Name) {
            callee += ":" + t_[k + 1].text;
            k += 2;
        }
        if (!is(k, "("))
            fail(at, callee, "unknown statement: the import reads assignments, for loops, functions and calls");
        std::size_t close = 0;
        const auto args = arguments(k, close);
        const int line = t_[at].line;
        if (callee == "gcs:send_text" || callee == "print") return close + 1;  // messages change nothing
        if (callee == "assert") {
            if (args.empty() || !is(args[0].first, "MotorsMatrix") || !is(args[0].first + 1, ":") ||
                !is(args[0].first + 2, "init"))
                fail(at, "assert", "only assert(MotorsMatrix:init(N), ...) is read");
            const std::size_t end = call(args[0].first);
            if (end != args[0].second) fail(end, "assert", "only assert(MotorsMatrix:init(N), ...) is read");
            return close + 1;
        }
        if (const auto f = functions_.find(callee); f != functions_.end()) {
            if (args.size() != f->second.params.size())
                fail(at, callee,
                     "takes " + std::to_string(f->second.params.size()) + " arguments, got " +
                         std::to_string(args.size()));
            Scope scope;
            for (std::size_t p = 0; p < args.size(); ++p)
                scope[f->second.params[p]] = argument(args[p], callee + " " + f->second.params[p]);
            if (++depth_ > 32) fail(at, callee, "calls itself too deeply");
            scopes_.push_back(std::move(scope));
            block(f->second.body, f->second.end);
            scopes_.pop_back();
            --depth_;
            return close + 1;
        }
        auto number = [&](std::size_t p, const char* name) { return argument(args[p], callee + " " + name); };
        auto integer = [&](std::size_t p, const char* name, int lo, int hi) {
            const double v = number(p, name);
            if (v != std::floor(v) || v < lo || v > hi)
                failAt(source_, line, callee + " " + name,
                       "must be a whole number " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " +
                           exactNumber(v));
            return static_cast<int>(v);
        };
        if (callee == "MotorsMatrix:add_motor_raw") {
            if (args.size() != 5)
                failAt(source_, line, callee,
                       "takes 5 arguments (motor, roll, pitch, yaw, testing_order), got " +
                           std::to_string(args.size()) +
                           "; a throttle factor is set with MotorsMatrix:set_throttle_factor(motor, factor)");
            const int m = integer(0, "motor", 0, kMaxRotors - 1);
            if (script_.addedOn.count(m))
                failAt(source_, line, callee + " motor",
                       "motor " + std::to_string(m) + " is added twice (first on line " +
                           std::to_string(script_.addedOn[m]) + ")");
            MotorFactors f;
            f.roll = number(1, "roll");
            f.pitch = number(2, "pitch");
            f.yaw = number(3, "yaw");
            f.testingOrder = integer(4, "testing_order", 0, 255);
            if (f.yaw == 0)
                failAt(source_, line, callee + " yaw",
                       "is 0 for motor " + std::to_string(m) + ": no drag torque, so no spin direction");
            script_.motors[m] = f;
            script_.addedOn[m] = line;
        } else if (callee == "MotorsMatrix:set_throttle_factor") {
            if (args.size() != 2) failAt(source_, line, callee, "takes 2 arguments (motor, factor)");
            const int m = integer(0, "motor", 0, kMaxRotors - 1);
            if (!script_.motors.count(m))
                failAt(source_, line, callee + " motor",
                       "motor " + std::to_string(m) + " is not added yet (ArduPilot refuses it)");
            const double f = number(1, "factor");
            if (f <= 0)
                failAt(source_, line, callee + " factor",
                       "must be positive, got " + exactNumber(f) + " (the rotor gives no thrust)");
            script_.motors[m].throttle = f;
        } else if (callee == "MotorsMatrix:init") {
            if (args.size() != 1) failAt(source_, line, callee, "takes 1 argument (the number of motors)");
            if (script_.initCount >= 0)
                failAt(source_, line, callee,
                       "is called twice (first on line " + std::to_string(script_.initLine) + ")");
            script_.initCount = integer(0, "expected_num_motors", 1, kMaxRotors);
            script_.initLine = line;
        } else if (callee == "motors:set_frame_string") {
            script_.frameNameLine = line;
            if (args.size() == 1 && args[0].second == args[0].first + 1 && t_[args[0].first].kind == LuaToken::String) {
                script_.frameName = t_[args[0].first].text;
                script_.frameNameRead = true;
            }
        } else {
            failAt(source_, line, printableText(callee),
                   "unknown call: only MotorsMatrix:add_motor_raw, MotorsMatrix:set_throttle_factor, "
                   "MotorsMatrix:init, motors:set_frame_string, gcs:send_text and the script's own functions are "
                   "read");
        }
        return close + 1;
    }

    // expression := term {(+|-) term}; term := unary {(*|/|%) unary}; unary := -unary | power;
    // power := primary [^ unary]. `label` names the value in a message.
    double expression(std::size_t& k, const std::string& label) {
        double v = term(k, label);
        while (is(k, "+") || is(k, "-")) {
            const bool plus = is(k++, "+");
            const double r = term(k, label);
            v = plus ? v + r : v - r;
        }
        return v;
    }
    double term(std::size_t& k, const std::string& label) {
        double v = unary(k, label);
        while (is(k, "*") || is(k, "/") || is(k, "%")) {
            const std::string op = t_[k++].text;
            const double r = unary(k, label);
            v = op == "*" ? v * r : op == "/" ? v / r : v - std::floor(v / r) * r;
        }
        return v;
    }
    double unary(std::size_t& k, const std::string& label) {
        if (is(k, "-")) return -unary(++k, label);
        const double base = primary(k, label);
        if (is(k, "^")) return std::pow(base, unary(++k, label));
        return base;
    }
    double primary(std::size_t& k, const std::string& label) {
        const LuaToken& tk = t_[k];
        if (tk.kind == LuaToken::Number) return t_[k++].number;
        if (is(k, "(")) {
            const double v = expression(++k, label);
            k = expect(k, ")", "closing the parenthesis");
            return v;
        }
        if (tk.kind == LuaToken::Name && tk.text == "math" && is(k + 1, ".") && t_[k + 2].kind == LuaToken::Name) {
            const std::string f = t_[k + 2].text;
            k += 3;
            if (f == "pi") return std::numbers::pi;
            k = expect(k, "(", "after math." + f);
            const double x = expression(k, label);
            k = expect(k, ")", "closing math." + f);
            if (f == "cos") return std::cos(x);
            if (f == "sin") return std::sin(x);
            if (f == "rad") return x * std::numbers::pi / 180;
            if (f == "deg") return x * 180 / std::numbers::pi;
            if (f == "sqrt") return std::sqrt(x);
            if (f == "abs") return std::abs(x);
            fail(k - 1, label, "math." + f + " is not read (cos, sin, rad, deg, sqrt, abs, pi are)");
        }
        if (tk.kind == LuaToken::Name) {
            if (const double* v = variable(tk.text)) {
                ++k;
                return *v;
            }
            fail(k, label,
                 "'" + tk.text +
                     "' is not a number defined before this line (the import reads numbers, "
                     "number variables and arithmetic on them)");
        }
        fail(k, label,
             "'" + tk.text +
                 "' is not a number (the import reads numbers, number variables and "
                 "arithmetic on them)");
    }

    std::vector<LuaToken> t_;
    std::string source_;
    std::vector<Scope> scopes_;
    std::map<std::string, Function> functions_;
    MotorScript script_;
    long steps_ = 0;
    int depth_ = 0;
};

}  // namespace

ImportResult importArdupilot(const std::string& text, const std::string& source, const ImportSettings& settings) {
    validateImportSettings(settings);
    ImportResult result;
    result.format = "ardupilot-scripting-matrix";
    MotorScript script = MotorScriptReader(luaTokens(text, source), source).run();
    std::map<int, MotorFactors>& motors = script.motors;
    const int initCount = script.initCount, initLine = script.initLine;
    const std::string& frameName = script.frameName;
    if (script.frameNameLine > 0 && !script.frameNameRead)
        result.notes.push_back("the frame name (line " + std::to_string(script.frameNameLine) +
                               ") is not a string literal; not read");
    if (initCount < 0)
        failAt(source, 0, "MotorsMatrix:init", "is missing (ArduPilot does not start a matrix without it)");
    if (static_cast<int>(motors.size()) != initCount)
        failAt(source, initLine, "MotorsMatrix:init",
               "expects " + std::to_string(initCount) + " motors but " + std::to_string(motors.size()) + " are added");
    for (int m = 0; m < initCount; ++m)
        if (!motors.count(m))
            failAt(source, initLine, "MotorsMatrix:add_motor_raw",
                   "motor " + std::to_string(m) + " is missing (motors 0.." + std::to_string(initCount - 1) +
                       " are needed)");
    if (motors.size() < 2) failAt(source, initLine, "MotorsMatrix:init", "a frame needs at least 2 motors");

    std::vector<MotorFactors> f;
    for (const auto& [m, factors] : motors) f.push_back(factors);
    normaliseLikeArduPilot(f);

    // Positions up to the per-axis scales L_x, L_y that the normalisation removed.
    const int n = static_cast<int>(f.size());
    std::vector<double> p(n), r(n);
    for (int i = 0; i < n; ++i) {
        p[i] = 2 * f[i].pitch / f[i].throttle;
        r[i] = 2 * f[i].roll / f[i].throttle;
    }
    const double R = settings.armLength_m.value_or(kDefaultArmLength);
    double s44 = 0, s22 = 0, s00 = 0, c4 = 0, c2 = 0;  // sum p^4, p^2 r^2, r^4, p^2, r^2
    for (int i = 0; i < n; ++i) {
        s44 += std::pow(p[i], 4);
        s22 += p[i] * p[i] * r[i] * r[i];
        s00 += std::pow(r[i], 4);
        c4 += p[i] * p[i];
        c2 += r[i] * r[i];
    }
    const double det = s44 * s00 - s22 * s22;
    double Lx = 0, Ly = 0;
    bool circle = false;
    if (det > 1e-9 * s44 * s00) {
        const double u = R * R * (c4 * s00 - c2 * s22) / det, v = R * R * (c2 * s44 - c4 * s22) / det;
        if (u > 0 && v > 0) {
            Lx = std::sqrt(u);
            Ly = std::sqrt(v);
            circle = true;
            for (int i = 0; i < n; ++i)
                if (std::abs(std::hypot(p[i] * Lx, r[i] * Ly) - R) > 1e-9 * R) circle = false;
        }
    }
    if (!circle) {
        double farthest = 0;
        for (int i = 0; i < n; ++i) farthest = std::max(farthest, std::hypot(p[i], r[i]));
        Lx = Ly = farthest > 0 ? R / farthest : R;
        bool onCircle = true;  // e.g. a quad X: |pitch| = |roll| everywhere, equal scales fit
        for (int i = 0; i < n; ++i)
            if (std::abs(std::hypot(p[i] * Lx, r[i] * Ly) - R) > 1e-9 * R) onCircle = false;
        if (!onCircle)
            result.notes.push_back(
                "the rotors do not fit one circle: x and y scaled equally, the farthest rotor at the arm length "
                "(ArduPilot's per-axis normalisation does not keep the frame's aspect ratio)");
        circle = onCircle;
    }
    if (circle)
        result.notes.push_back("rotor positions rebuilt on the circle of radius " + exactNumber(R) +
                               " m: ArduPilot's factors are normalised per axis, so a frame longer than wide (a "
                               "rectangle, not a square) comes back with the proportions of the circle");

    const double B = settings.thrustCoefficient.value_or(kDefaultThrustCoefficient);
    const double D = settings.dragCoefficient.value_or(kDefaultDragCoefficient);
    Airframe& a = result.airframe;
    a.name = frameName.empty() ? settings.name : frameName;
    a.mass_kg = settings.mass_kg;
    a.inertia_kgm2 = settings.inertia_kgm2;
    a.gravity_mps2 = settings.gravity_mps2;
    a.rotorInertia_kgm2 = settings.rotorInertia_kgm2;
    // Motors with the same roll and pitch factors are a coaxial stack (ArduPilot's OCTAQUAD, Y6): the
    // factors carry no height, so they are stacked --coaxial-spacing apart, the lower-numbered
    // motor on top (ArduPilot's own frames list the top motor of each pair first).
    const double spacing = settings.coaxialSpacing_m.value_or(kDefaultCoaxialSpacing);
    auto stacked = [&](int i, int j) {
        return std::abs(p[i] - p[j]) <= 1e-9 * std::max(1.0, std::abs(p[i])) &&
               std::abs(r[i] - r[j]) <= 1e-9 * std::max(1.0, std::abs(r[i]));
    };
    std::string stacks;
    for (int i = 0; i < n; ++i) {
        int above = 0, count = 0;
        for (int j = 0; j < n; ++j)
            if (stacked(i, j)) {
                ++count;
                if (j < i) ++above;
            }
        Rotor rotor;
        rotor.position_m = {p[i] * Lx, r[i] * Ly, ((count - 1) / 2.0 - above) * spacing};
        rotor.axis = Eigen::Vector3d::UnitZ();
        rotor.spin = f[i].yaw > 0 ? Spin::CCW : Spin::CW;
        rotor.thrustCoefficient = B * f[i].throttle;
        rotor.dragCoefficient = D * std::abs(f[i].yaw) / 0.5;
        rotor.omegaMax_radps = settings.omegaMax_radps.value_or(kDefaultOmegaMax);
        a.rotors.push_back(rotor);
        if (above == 0 && count > 1) {
            std::string stack = "M" + std::to_string(i + 1);
            for (int j = i + 1; j < n; ++j)
                if (stacked(i, j)) stack += " above M" + std::to_string(j + 1);
            stacks += (stacks.empty() ? "" : ", ") + stack;
        }
    }
    if (!stacks.empty())
        result.notes.push_back("coaxial rotors (the same roll and pitch factors) stacked " + exactNumber(spacing) +
                               " m apart, the lower-numbered motor on top: " + stacks +
                               " (the factors carry no height; --coaxial-spacing)");
    std::vector<int> lineOfRotor;
    for (const auto& [m, line] : script.addedOn) lineOfRotor.push_back(line);
    validateImportedAirframe(a, source, lineOfRotor);
    if (!settings.armLength_m) result.notes.push_back("arm length not given: " + exactNumber(R) + " m");
    if (!settings.thrustCoefficient) result.notes.push_back("thrust coefficient not given: b = " + exactNumber(B));
    if (!settings.dragCoefficient) result.notes.push_back("drag coefficient not given: d = " + exactNumber(D));
    if (!settings.omegaMax_radps)
        result.notes.push_back("omega_max not given: " + exactNumber(kDefaultOmegaMax) + " rad/s");
    return result;
}

std::vector<std::string> ardupilotExportLosses(const Airframe& airframe) {
    ardupilotFactors(airframe);  // validates: an airframe ArduPilot can take
    const std::vector<int> rotors = ardupilotMotorRotors(airframe);
    std::vector<std::string> notes;
    for (int i = 0; i < airframe.rotorCount(); ++i)
        if (std::find(rotors.begin(), rotors.end(), i) == rotors.end()) {
            const Eigen::Vector3d a = airframe.rotors[i].axis.normalized();
            char axis[96];
            std::snprintf(axis, sizeof axis, "(%.3g, %.3g, %.3g)", a.x() + 0.0, a.y() + 0.0, a.z() + 0.0);
            notes.push_back("M" + std::to_string(i + 1) + " is left out of the motor matrix: its thrust axis " + axis +
                            " is more than 60 degrees from up, and ArduPilot mixes every matrix motor into roll, "
                            "pitch, yaw and throttle (a forward motor is its own output)");
        }
    ImportSettings s;
    s.mass_kg = airframe.mass_kg;
    s.inertia_kgm2 = airframe.inertia_kgm2;
    s.gravity_mps2 = airframe.gravity_mps2;
    double arm = 0, b = 0, d = 0;
    for (int i : rotors) {
        const Rotor& r = airframe.rotors[i];
        arm = std::max(arm, std::hypot(r.position_m.x(), r.position_m.y()));
        b = std::max(b, r.thrustCoefficient);
        d = std::max(d, r.dragCoefficient);
    }
    s.armLength_m = arm;
    s.thrustCoefficient = b;
    s.dragCoefficient = d;
    s.omegaMax_radps = airframe.rotors[rotors[0]].omegaMax_radps;
    Airframe back;
    try {
        back = importArdupilot(exportArdupilot(airframe), "export", s).airframe;
    } catch (const ValidationError& e) {
        notes.push_back(std::string("a re-import of the file is refused: ") + e.what());
        return notes;
    }
    LostValueReasons why;
    why.position =
        "ArduPilot's roll and pitch factors are b y and b x each divided by its own largest value, so the arm "
        "lengths and the frame's x:y proportions are not in the file (the import puts the rotors on the circle of "
        "--arm-length, here the farthest rotor's)";
    why.height = "the factors carry no height; the import sets z = 0";
    why.axis =
        "the factors carry no thrust direction; the import makes every axis vertical (a tilted rotor's lateral "
        "force is not in ArduPilot's matrix)";
    why.thrustCoefficient =
        "the throttle factors carry b a_z up to one scale (--thrust-coefficient, here the largest b)";
    why.dragCoefficient =
        "the yaw factors carry the yaw torque up to one scale (--drag-coefficient, here the largest d)";
    char omega[32];
    std::snprintf(omega, sizeof omega, "%.6g", *s.omegaMax_radps);
    why.omegaMax = "the factors carry no speed limit; the import gives every rotor --omega-max (here " +
                   std::string(omega) + " rad/s)";
    for (const std::string& note : lostValues(airframe, rotors, back, why)) notes.push_back(note);
    return notes;
}

}  // namespace mavrisk::exchange
