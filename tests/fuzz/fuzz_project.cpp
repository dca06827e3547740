// libFuzzer target: the project loader (preset `fuzz`).
#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return mavrisk::fuzz::project(data, size);
}
