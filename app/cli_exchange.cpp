// mavrisk export / import: airframes to and from PX4, ArduPilot and Gazebo (docs/cli.md,
// docs/flight-stacks.md). The conversions are the engine's (core/exchange); this file only reads
// arguments and files.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "app/cli.h"
#include "core/base/errors.h"
#include "core/base/input_files.h"
#include "core/exchange/ardupilot.h"
#include "core/exchange/px4.h"
#include "core/exchange/sdf.h"
#include "core/project/project.h"

namespace mavrisk::cli {

namespace {

std::string readText(const std::string& path) { return readInputFile(path, "a flight-stack file"); }

// An output that is the input (also through another path) is refused before any work.
void refuseOutputIsInput(const std::string& output, const std::string& input) {
    if (output == "-") return;
    std::error_code ec;
    if (output == input || std::filesystem::equivalent(output, input, ec))
        throw ValidationError("-o", "'" + output + "' is the input file; choose another output");
}

double numberArg(const std::string& flag, const std::string& value) {
    double v = 0;
    if (!exchange::parseNumber(value, v) || v <= 0)
        throw ValidationError(flag, "must be a positive number, got '" + value + "'");
    return v;
}

const char* kExportHelp =
    "Usage: mavrisk export FORMAT PROJECT [-o FILE|-] [--gazebo gz|classic]\n"
    "  FORMAT  px4          PX4 control-allocation geometry as a QGroundControl parameter file\n"
    "          px4-script   the same as 'param set-default' lines (an airframe file's body)\n"
    "          ardupilot    ArduPilot scripting motor matrix (Lua, FRAME_CLASS 15)\n"
    "          sdf          Gazebo SDF model: rotor links, joints, one MulticopterMotorModel per rotor;\n"
    "                       --gazebo gz (default): Gazebo (gz-sim) as PX4's gz simulation spawns it,\n"
    "                       --gazebo classic: Gazebo Classic with PX4's libgazebo_motor_model.so\n"
    "Output goes to standard output without -o. Conventions: docs/flight-stacks.md.\n";

const char* kImportHelp =
    "Usage: mavrisk import FORMAT FILE -o PROJECT.json|- [--mass KG] [--inertia IXX,IYY,IZZ]\n"
    "                     [--omega-max RAD_S] [--thrust-coefficient B]\n"
    "                     [--drag-coefficient D] [--arm-length M]\n"
    "                     [--coaxial-spacing M]                        (ardupilot only)\n"
    "  FORMAT  px4        a QGroundControl parameter file or a 'param set'/'param set-default' script\n"
    "                     (detected from the file)\n"
    "          ardupilot  an ArduPilot scripting motor matrix (MotorsMatrix:add_motor_raw lines)\n"
    "What the file does not carry (defaults: the paper's octocopter): --mass 1.8, --inertia\n"
    "0.0429,0.0429,0.0748, --omega-max 874 (PX4: b = CT / omega_max^2; with --thrust-coefficient\n"
    "instead, omega_max = sqrt(CT / b)). ArduPilot carries no lengths or coefficients: --arm-length\n"
    "0.211, --thrust-coefficient 8.5485e-6, --drag-coefficient 1.3678e-7 by default; motors with\n"
    "the same roll and pitch factors are stacked --coaxial-spacing 0.1 m apart (coaxial pairs).\n"
    "Conventions: docs/flight-stacks.md.\n";

}  // namespace

int runExport(const Args& args, std::ostream& out, std::ostream& err) {
    if (hasFlag(args, "--help") || hasFlag(args, "-h")) {
        out << kExportHelp;
        return kExitOk;
    }
    std::string format, projectPath, target = "-", value, gazebo;
    for (std::size_t i = 0; i < args.size(); ++i) {
        if (takeValue(args, i, "-o", value) || takeValue(args, i, "--output", value))
            target = value;
        else if (takeValue(args, i, "--gazebo", value))
            gazebo = value;
        else if (format.empty() && !args[i].empty() && args[i][0] != '-')
            format = args[i];
        else
            takeProjectArgument(args[i], projectPath);
    }
    if (format.empty()) throw UsageError{"no format given (px4, px4-script, ardupilot, sdf)"};
    if (projectPath.empty()) throw UsageError{"no project given"};
    if (format != "px4" && format != "px4-script" && format != "ardupilot" && format != "sdf")
        throw UsageError{"unknown format '" + format + "' (px4, px4-script, ardupilot, sdf)"};
    exchange::SdfSettings sdf;
    if (!gazebo.empty()) {
        if (format != "sdf") throw UsageError{"--gazebo is for the sdf format"};
        if (gazebo == "classic")
            sdf.target = exchange::GazeboTarget::Classic;
        else if (gazebo != "gz")
            throw UsageError{"--gazebo needs gz or classic, got '" + gazebo + "'"};
    }
    refuseOutputIsInput(target, projectPath);
    const Project project = loadProject(projectPath);
    std::string text;
    std::vector<std::string> notes;
    if (format == "px4") {
        text = exchange::exportPx4(project.airframe, exchange::Px4Format::QgcParameterFile);
        notes = exchange::px4ExportLosses(project.airframe);
    } else if (format == "px4-script") {
        text = exchange::exportPx4(project.airframe, exchange::Px4Format::ParamScript);
        notes = exchange::px4ExportLosses(project.airframe);
    } else if (format == "ardupilot") {
        text = exchange::exportArdupilot(project.airframe);
        notes = exchange::ardupilotExportLosses(project.airframe);
    } else {
        text = exchange::exportSdf(project.airframe, sdf);
    }
    writeOutput(target, text, out);
    for (const std::string& note : notes) err << "mavrisk export: note: " << printableText(note) << "\n";
    return kExitOk;
}

int runImport(const Args& args, std::ostream& out, std::ostream& err) {
    if (hasFlag(args, "--help") || hasFlag(args, "-h")) {
        out << kImportHelp;
        return kExitOk;
    }
    std::string format, input, target, value;
    exchange::ImportSettings settings;
    for (std::size_t i = 0; i < args.size(); ++i) {
        if (takeValue(args, i, "-o", value) || takeValue(args, i, "--output", value)) {
            target = value;
        } else if (takeValue(args, i, "--mass", value)) {
            settings.mass_kg = numberArg("--mass", value);
        } else if (takeValue(args, i, "--inertia", value)) {
            std::istringstream parts(value);
            std::string part;
            int k = 0;
            while (std::getline(parts, part, ',')) {
                if (k == 3) throw ValidationError("--inertia", "needs three values IXX,IYY,IZZ, got '" + value + "'");
                settings.inertia_kgm2[k++] = numberArg("--inertia", part);
            }
            if (k != 3) throw ValidationError("--inertia", "needs three values IXX,IYY,IZZ, got '" + value + "'");
        } else if (takeValue(args, i, "--omega-max", value)) {
            settings.omegaMax_radps = numberArg("--omega-max", value);
        } else if (takeValue(args, i, "--thrust-coefficient", value)) {
            settings.thrustCoefficient = numberArg("--thrust-coefficient", value);
        } else if (takeValue(args, i, "--drag-coefficient", value)) {
            settings.dragCoefficient = numberArg("--drag-coefficient", value);
        } else if (takeValue(args, i, "--arm-length", value)) {
            settings.armLength_m = numberArg("--arm-length", value);
        } else if (takeValue(args, i, "--coaxial-spacing", value)) {
            settings.coaxialSpacing_m = numberArg("--coaxial-spacing", value);
        } else if (format.empty() && !args[i].empty() && args[i][0] != '-') {
            format = args[i];
        } else {
            takeProjectArgument(args[i], input);
        }
    }
    if (format.empty()) throw UsageError{"no format given (px4, ardupilot)"};
    if (format != "px4" && format != "ardupilot") throw UsageError{"unknown format '" + format + "' (px4, ardupilot)"};
    if (format == "px4" && (settings.dragCoefficient || settings.armLength_m || settings.coaxialSpacing_m))
        throw UsageError{
            "--drag-coefficient, --arm-length and --coaxial-spacing are for ardupilot (PX4 files carry them)"};
    if (input.empty()) throw UsageError{"no file to import given"};
    if (target.empty()) throw UsageError{"no output project given (-o PROJECT.json, or -o - for standard output)"};
    refuseOutputIsInput(target, input);
    settings.name = exchange::stemOf(input);
    const std::string text = readText(input);
    const exchange::ImportResult result =
        format == "px4" ? exchange::importPx4(text, input, settings) : exchange::importArdupilot(text, input, settings);
    Project project;
    project.name = result.airframe.name;
    project.airframe = result.airframe;
    for (const std::string& note : result.notes) err << "mavrisk import: note: " << printableText(note) << "\n";
    writeOutput(target, projectToJsonText(project), out);
    return kExitOk;
}

}  // namespace mavrisk::cli
