#pragma once
// Fuzz entry points (docs/development.md), shared by the libFuzzer executables (preset `fuzz`) and by
// fuzz_replay, which runs the seed corpus and the regression files in the normal test suite.
// Each returns 0; a finding (an exception that is not the engine's typed error, an exit 3 of a
// command, a broken round trip) prints what happened and aborts.
#include <cstddef>
#include <cstdint>

namespace mavrisk::fuzz {

// The project loader: projectFromJsonText on the bytes; a project that loads must save and load
// back to the same text, and its stored design's plans must evaluate to finite values. The same
// bytes go through the campaign-part reader of `campaign merge` (what loads must merge or be
// refused with a ValidationError).
int project(const std::uint8_t* data, std::size_t size);

// The command-line parsers. The first byte picks: fault specs (parseFaultSpec, the rotor count from
// the second byte), mission CSV (missionFromCsv; what loads must round-trip through missionToCsv),
// or a command line of `analyze`, `hull` or `preset` (arguments separated by newlines) run on the
// bundled quadcopter, which must end with exit 0, 1 or 2.
int cli(const std::uint8_t* data, std::size_t size);

}  // namespace mavrisk::fuzz
