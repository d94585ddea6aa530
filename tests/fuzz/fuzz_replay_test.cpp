// The fuzz corpus replayed on every ctest run: each target gets its corpus files
// (tests/fuzz/corpus/<target>/, seeds and regression cases) and then a bounded random-mutation
// loop with a fixed seed. A harness that aborts, throws or trips a sanitizer fails the run.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "fuzz_mutator.h"
#include "fuzz_targets.h"

namespace basso::fuzz {
namespace {

std::vector<std::string> corpus(std::string_view target) {
  std::vector<std::string> out;
  const std::filesystem::path dir =
      std::filesystem::path(BASSO_SOURCE_DIR) / "tests/fuzz/corpus" / target;
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());  // a fixed order: the mutation loop is reproducible
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    out.push_back(s.str());
  }
  return out;
}

void run(const Target& t, const std::string& input) {
  t.run(Bytes(reinterpret_cast<const std::uint8_t*>(input.data()), input.size()));
}

class FuzzReplay : public ::testing::TestWithParam<Target> {};

TEST_P(FuzzReplay, CorpusAndTwentyThousandMutationsHold) {
  const Target& t = GetParam();
  const auto seeds = corpus(t.name);
  ASSERT_FALSE(seeds.empty()) << "no corpus for " << t.name;
  for (const auto& s : seeds) run(t, s);
  Mutator m(seeds, 0x6261'7373'6f00ull);  // "basso"
  for (int i = 0; i < 20000; ++i) run(t, m.next());
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzReplay, ::testing::ValuesIn(targets()),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

}  // namespace
}  // namespace basso::fuzz
