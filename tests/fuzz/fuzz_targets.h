#pragma once
// Fuzz harnesses of basso's parsers: one function per target, each taking arbitrary bytes. A
// harness returns normally for every input (a refusal is a Result error, never a throw, a crash,
// a hang or a sanitizer report) and checks what must hold of an error (it says what is wrong).
// Run by the corpus replay (fuzz_replay_test.cpp, ctest), the standalone mutation driver
// (fuzz_driver.cpp) and libFuzzer (fuzz_libfuzzer.cpp, the fuzz build: scripts/build.sh fuzz,
// scripts/fuzz.sh; docs/reliability.md). A new target goes into the table of targets() in
// fuzz_targets.cpp, one `{"name", function},` per line (tests/CMakeLists.txt reads it from there).

#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace basso::fuzz {

using Bytes = std::span<const std::uint8_t>;
using Harness = void (*)(Bytes);

struct Target {
  std::string_view name;  // also the corpus folder: tests/fuzz/corpus/<name>/
  Harness run;
};

// Every target, in a fixed order.
const std::vector<Target>& targets();

}  // namespace basso::fuzz
