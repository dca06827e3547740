// mavrisk-studio: the GUI part of mavrisk (Qt widgets, VTK). `mavrisk` starts it for the studio
// (`mavrisk [PROJECT.json]`) and for `mavrisk report ...`; it can be run directly the same way.
#include <filesystem>
#include <iostream>
#include <string>

#include "app/cli.h"
#include "app/process_memory.h"
#include "app/studio.h"

namespace mavrisk::cli {
int runReport(const Args&, std::ostream&, std::ostream&);  // app/cli_report.cpp
}

namespace {

// The sample projects: <prefix>/share/mavrisk/projects beside <prefix>/bin, installed or in the
// build tree (which mirrors the install layout), so no source-tree path is baked in.
std::string sampleProjectsDir(const char* argv0) {
    std::error_code ec;
    std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (ec) exe = std::filesystem::absolute(argv0, ec);
    return (exe.parent_path().parent_path() / "share" / "mavrisk" / "projects").lexically_normal().string();
}

}  // namespace

int main(int argc, char** argv) {
    using namespace mavrisk::cli;
    if (argc >= 2 && std::string(argv[1]) == "report") {
        mavrisk::app::keepFreedMemoryForReuse();  // runStudio sets it for the studio
        const Command report{"report", "project report as PDF or HTML", runReport};
        return runCommand(report, Args(argv + 2, argv + argc), std::cout, std::cerr);
    }
    const std::string projects = sampleProjectsDir(argv[0]);
    return mavrisk::runStudio(argc, argv, projects.c_str());
}
