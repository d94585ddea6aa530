#pragma once
// A deterministic byte mutator for the fuzz harnesses (fuzz_targets.h): the same seed gives the
// same inputs on every machine (std::mt19937_64 is specified by the standard), so the replay in
// ctest is reproducible and a failing case can be re-made from its iteration number.

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace basso::fuzz {

class Mutator {
 public:
  // `seeds`: the corpus files' contents (at least one; an empty one is fine).
  Mutator(std::vector<std::string> seeds, std::uint64_t seed)
      : seeds_(std::move(seeds)), rng_(seed) {
    if (seeds_.empty()) seeds_.emplace_back();
  }
  // The next input: a seed with 1..8 mutations (bit flips, bytes, tokens, cuts, copies, splices),
  // at most `max_size` bytes.
  std::string next(std::size_t max_size = 1 << 16) {
    std::string s = seeds_[pick(seeds_.size())];
    const int rounds = 1 + static_cast<int>(pick(8));
    for (int r = 0; r < rounds; ++r) mutate(s);
    if (s.size() > max_size) s.resize(max_size);
    return s;
  }

 private:
  std::size_t pick(std::size_t n) {
    return n == 0 ? 0 : std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_);
  }
  void mutate(std::string& s) {
    // Tokens that reach the parsers' edges: huge and odd numbers, nesting, line ends, NULs.
    static const char* tokens[] = {"1e400",       "-1",         "0",      "NaN",
                                   "1e-6",        "4294967296", "-0",     "99999999999999999999",
                                   "{",           "}",          "[",      "]",
                                   "\"",          "\\u0000",    "\r\n",   "\n",
                                   "\0",          "\xff\xfe",   "--X",    "--X--",
                                   "\r\n\r\n",    ";",          "(",      ")",
                                   "G2",          "G91",        "R",      "%",
                                   "ok",          "error:",     "ALARM:", "<Idle|",
                                   "|Bf:",        "facet",      "vertex", "v ",
                                   "f ",          "ply\n",      "OFF\n",  "element vertex ",
                                   "end_header\n"};
    const std::size_t n = s.size();
    switch (pick(n == 0 ? 2 : 8)) {
      case 0:
        s.insert(pick(n + 1), tokens[pick(std::size(tokens))]);
        break;
      case 1:
        s.insert(pick(n + 1), std::string(1 + pick(4), static_cast<char>(pick(256))));
        break;
      case 2:
        s[pick(n)] ^= static_cast<char>(1 << pick(8));
        break;
      case 3:
        s[pick(n)] = static_cast<char>(pick(256));
        break;
      case 4:
        s.erase(pick(n), 1 + pick(16));
        break;
      case 5: {  // copy a range elsewhere
        const std::size_t at = pick(n), len = 1 + pick(std::min<std::size_t>(n - at, 64));
        s.insert(pick(n + 1), s.substr(at, len));
        break;
      }
      case 6: {  // splice: a piece of another seed
        const std::string& o = seeds_[pick(seeds_.size())];
        if (!o.empty()) s.insert(pick(n + 1), o.substr(pick(o.size()), 1 + pick(64)));
        break;
      }
      default:
        s.resize(pick(n + 1));
        break;  // truncate
    }
  }

  std::vector<std::string> seeds_;
  std::mt19937_64 rng_;
};

}  // namespace basso::fuzz
