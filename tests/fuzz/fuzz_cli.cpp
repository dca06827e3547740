// libFuzzer target: command-line arguments, fault specs and mission CSV (preset `fuzz`).
#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return mavrisk::fuzz::cli(data, size);
}
