// mavrisk: with a command (analyze, hull, ...) runs headless; with no argument or a project file
// opens the studio.
#include <iostream>
#include <string>

#include "app/cli.h"
#include "core/output_files.h"

#ifdef MAVRISK_WITH_GUI
#include "app/studio.h"
namespace mavrisk::cli {
int runReport(const Args&, std::ostream&, std::ostream&);  // app/cli_report.cpp (needs Qt)
}
#endif

namespace {

// Commands that need Qt live outside cli.cpp's Qt-free table.
std::vector<mavrisk::cli::Command> qtCommands() {
#ifdef MAVRISK_WITH_GUI
    return {{"report", "project report as PDF or HTML: airframe, faults, sets, planners, simulation",
             mavrisk::cli::runReport}};
#else
    return {};
#endif
}

void printUsage(std::ostream& out) {
    out << "Usage: mavrisk [PROJECT.json]        open the studio (default: the bundled octocopter)\n"
           "       mavrisk COMMAND [OPTIONS]     run headless\n\nCommands:\n";
    auto all = mavrisk::cli::commands();
    for (const auto& c : qtCommands()) all.push_back(c);
    for (const auto& c : all)
        out << "  " << c.name << std::string(14 - std::string(c.name).size(), ' ') << c.summary << "\n";
    out << "\nmavrisk COMMAND --help describes a command. mavrisk --version prints the version.\n";
}

}  // namespace

int main(int argc, char** argv) {
    using namespace mavrisk::cli;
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
        for (const Command& c : qtCommands())
            if (first == c.name) return runCommand(c, Args(argv + 2, argv + argc), std::cout, std::cerr);
        if (first.size() > 1 && first[0] == '-') {
            std::cerr << "mavrisk: unknown option '" << first << "' (see mavrisk --help)\n";
            return kExitUsage;
        }
        if (first.find('.') == std::string::npos && first.find('/') == std::string::npos) {
            std::cerr << "mavrisk: unknown command '" << first << "' (see mavrisk --help)\n";
            return kExitUsage;
        }
    }
#ifdef MAVRISK_WITH_GUI
    return mavrisk::runStudio(argc, argv, MAVRISK_PROJECTS_DIR);
#else
    std::cerr << "mavrisk: this build has no studio (configured with MAVRISK_BUILD_GUI=OFF); see mavrisk --help\n";
    return kExitUsage;
#endif
}
