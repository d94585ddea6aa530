// The libFuzzer entry of one target (the fuzz build: BASSO_FUZZ, scripts/build.sh fuzz). Compiled
// once per target with BASSO_FUZZ_TARGET naming it; the harness is the same function the corpus
// replay and basso_fuzz run (fuzz_targets.cpp). Run as
//   build/fuzz/tests/fuzz_<target> -runs=1000000 WORK_CORPUS tests/fuzz/corpus/<target>
// (scripts/fuzz.sh runs every target and keeps the figures).
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "fuzz_targets.h"

namespace {

basso::fuzz::Harness harness() {
  for (const auto& t : basso::fuzz::targets())
    if (t.name == BASSO_FUZZ_TARGET) return t.run;
  std::fprintf(stderr, "fuzz: no target '%s'\n", BASSO_FUZZ_TARGET);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const basso::fuzz::Harness run = harness();
  run(basso::fuzz::Bytes(data, size));
  return 0;
}
