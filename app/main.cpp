// mavrisk: with a command (analyze, hull, plan, simulate, ...) runs headless; with no argument or a
// project file opens the studio. This executable links the engine only (no Qt, no VTK), so batch
// runs start in milliseconds; the studio and `report` (Qt widgets, VTK) live in mavrisk-studio
// beside it, which it starts in its place when asked for them.
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "app/cli.h"
#include "app/process_memory.h"
#include "core/base/errors.h"
#include "core/base/output_files.h"

namespace {

// The GUI part's commands, run by mavrisk-studio.
struct StudioCommand {
    const char* name;
    const char* summary;
};
constexpr StudioCommand kStudioCommands[] = {
    {"report", "project report as PDF or HTML: airframe, faults, sets, planners, simulation"},
};

std::filesystem::path executablePath(const char* argv0) {
    std::error_code ec;
    std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (ec) exe = std::filesystem::absolute(argv0, ec);
    return exe;
}

// Replaces this process by mavrisk-studio (same folder) with the same arguments; returns only on
// failure.
int runStudioExecutable(int argc, char** argv) {
    const std::filesystem::path studio = executablePath(argv[0]).parent_path() / "mavrisk-studio";
    std::vector<char*> args;
    std::string program = studio.string();
    args.push_back(program.data());
    for (int i = 1; i < argc; ++i) args.push_back(argv[i]);
    args.push_back(nullptr);
    ::execv(program.c_str(), args.data());
    const int error = errno;
    std::cerr << "mavrisk: the studio part " << program << " cannot be started (" << std::strerror(error)
              << "); this installation may be headless only (see mavrisk --help)\n";
    return mavrisk::cli::kExitUsage;
}

void printUsage(std::ostream& out) {
    out << "Usage: mavrisk [PROJECT.json]        open the studio (default: the bundled octocopter)\n"
           "       mavrisk COMMAND [OPTIONS]     run headless\n\nCommands:\n";
    for (const auto& c : mavrisk::cli::commands())
        out << "  " << c.name << std::string(14 - std::string(c.name).size(), ' ') << c.summary << "\n";
    for (const auto& c : kStudioCommands)
        out << "  " << c.name << std::string(14 - std::string(c.name).size(), ' ') << c.summary << "\n";
    out << "\nmavrisk COMMAND --help describes a command. mavrisk --version prints the version.\n";
}

}  // namespace

int main(int argc, char** argv) {
    using namespace mavrisk::cli;
    mavrisk::app::keepFreedMemoryForReuse();
    if (argc >= 2) {
        const std::string first = argv[1];
        if (first == "--help" || first == "-h" || first == "help") {
            printUsage(std::cout);
            return kExitOk;
        }
        if (first == "--version") {
            std::cout << "mavrisk " << MAVRISK_VERSION << "\n";
            return kExitOk;
        }
        mavrisk::installTempFileCleanup();  // a command killed by a signal leaves no temporary file
        if (const Command* c = findCommand(first))
            return runCommand(*c, Args(argv + 2, argv + argc), std::cout, std::cerr);
        for (const auto& c : kStudioCommands)
            if (first == c.name) return runStudioExecutable(argc, argv);
        if (first.size() > 1 && first[0] == '-') {
            std::cerr << "mavrisk: unknown option '" << mavrisk::printableText(first) << "' (see mavrisk --help)\n";
            return kExitUsage;
        }
        if (first.find('.') == std::string::npos && first.find('/') == std::string::npos) {
            std::cerr << "mavrisk: unknown command '" << mavrisk::printableText(first) << "' (see mavrisk --help)\n";
            return kExitUsage;
        }
    }
    return runStudioExecutable(argc, argv);
}
