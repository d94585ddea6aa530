// basso_fuzz: a longer mutation run of one target, for the documented runs of
// docs/reliability.md. usage: basso_fuzz TARGET ITERATIONS [SEED] — prints executions, seconds
// and executions per second; a finding aborts (the iteration number re-makes its input;
// BASSO_FUZZ_SAVE=FILE keeps the input being run).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "fuzz_mutator.h"
#include "fuzz_targets.h"

int main(int argc, char** argv) {
  using namespace basso::fuzz;
  if (argc < 3) {
    std::fprintf(stderr, "usage: basso_fuzz TARGET ITERATIONS [SEED]\ntargets:");
    for (const auto& t : targets())
      std::fprintf(stderr, " %.*s", static_cast<int>(t.name.size()), t.name.data());
    std::fprintf(stderr, "\n");
    return 2;
  }
  const Target* target = nullptr;
  for (const auto& t : targets())
    if (t.name == argv[1]) target = &t;
  if (!target) {
    std::fprintf(stderr, "basso_fuzz: no target '%s'\n", argv[1]);
    return 2;
  }
  const long long iterations = std::atoll(argv[2]);
  const std::uint64_t seed = argc > 3 ? std::strtoull(argv[3], nullptr, 0) : 1;
  std::vector<std::string> seeds;
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(BASSO_SOURCE_DIR) /
                                                           "tests/fuzz/corpus" / target->name)) {
    std::ifstream in(e.path(), std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    seeds.push_back(s.str());
  }
  Mutator m(seeds, seed);
  const char* save = std::getenv("BASSO_FUZZ_SAVE");
  const auto t0 = std::chrono::steady_clock::now();
  for (long long i = 0; i < iterations; ++i) {
    const std::string input = m.next();
    if (save) {  // BASSO_FUZZ_SAVE=FILE: each input is written there first, to keep a finding
      std::ofstream(save, std::ios::binary | std::ios::trunc) << input;
    }
    target->run(Bytes(reinterpret_cast<const std::uint8_t*>(input.data()), input.size()));
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%s: %lld executions in %.1f s (%.0f/s), seed %llu, 0 crashes\n", argv[1], iterations,
              s, iterations / s, static_cast<unsigned long long>(seed));
  return 0;
}
