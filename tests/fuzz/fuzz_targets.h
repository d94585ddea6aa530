#pragma once
// Fuzz harnesses of basso's parsers: one function per target, each taking arbitrary bytes. A
// harness returns normally for every input (a refusal is a Result error, never a throw, a crash,
// a hang or a sanitizer report) and checks what must hold of an error (it says what is wrong).
// Run by the corpus replay (fuzz_replay_test.cpp, ctest), the standalone mutation driver
// (fuzz_driver.cpp); a libFuzzer build is not wired yet (docs/reliability.md).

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
