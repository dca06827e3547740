// Runs files through the fuzz entry points without libFuzzer (part of the normal test suite):
//   fuzz_replay project FILE_OR_FOLDER...   the project loader
//   fuzz_replay cli FILE_OR_FOLDER...       the command-line parsers
// A finding aborts (the test fails with the message); otherwise prints how many files ran.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz_targets.h"

int main(int argc, char** argv) {
    namespace fs = std::filesystem;
    if (argc < 3) {
        std::fprintf(stderr, "usage: fuzz_replay project|cli FILE_OR_FOLDER...\n");
        return 2;
    }
    const std::string target = argv[1];
    if (target != "project" && target != "cli") {
        std::fprintf(stderr, "fuzz_replay: unknown target '%s'\n", target.c_str());
        return 2;
    }
    std::vector<fs::path> files;
    for (int i = 2; i < argc; ++i) {
        const fs::path p = argv[i];
        if (fs::is_directory(p)) {
            for (const auto& e : fs::directory_iterator(p))
                if (e.is_regular_file() && e.path().extension() != ".tsv" && e.path().extension() != ".py")
                    files.push_back(e.path());
        } else if (fs::is_regular_file(p)) {
            files.push_back(p);
        } else {
            std::fprintf(stderr, "fuzz_replay: %s does not exist\n", argv[i]);
            return 2;
        }
    }
    if (files.empty()) {
        std::fprintf(stderr, "fuzz_replay: no files\n");
        return 2;
    }
    for (const fs::path& f : files) {
        std::ifstream in(f, std::ios::binary);
        const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        const auto* bytes = reinterpret_cast<const std::uint8_t*>(data.data());
        if (target == "project")
            mavrisk::fuzz::project(bytes, data.size());
        else
            mavrisk::fuzz::cli(bytes, data.size());
    }
    std::printf("fuzz_replay %s: %zu files, no finding\n", target.c_str(), files.size());
    return 0;
}
