// The UTF-8 checks behind issue 18 item 7 (server/src/json_text.h), against nlohmann's own UTF-8
// validation on random bytes, and the JSON path of an out-of-range number.
#include "../../server/src/json_text.h"

#include <gtest/gtest.h>

#include <random>

namespace basso::server {
namespace {

// nlohmann refuses to dump ill-formed UTF-8: the brute-force oracle.
bool nlohmann_accepts(const std::string& s) {
  try {
    (void)nlohmann::json(s).dump();
    return true;
  } catch (const nlohmann::json::type_error&) {
    return false;
  }
}

TEST(JsonText, Utf8CheckAgreesWithNlohmannOnRandomBytes) {
  std::mt19937 rng(5);
  // Bytes drawn mostly from the interesting ranges: ASCII, continuations, lead bytes.
  const unsigned char pool[] = {'a',  0x7F, 0x80, 0x8F, 0x90, 0x9F, 0xA0, 0xBF, 0xC0, 0xC1,
                                0xC2, 0xDF, 0xE0, 0xED, 0xEF, 0xF0, 0xF4, 0xF5, 0xFF};
  int valid = 0;
  for (int i = 0; i < 20000; ++i) {
    std::string s;
    const int n = std::uniform_int_distribution<int>(1, 6)(rng);
    for (int k = 0; k < n; ++k) s += static_cast<char>(pool[rng() % sizeof pool]);
    ASSERT_EQ(is_utf8(s), nlohmann_accepts(s)) << testing::PrintToString(s);
    valid += is_utf8(s);
    const std::string fixed = utf8_lossy(s);
    EXPECT_TRUE(is_utf8(fixed));
    if (is_utf8(s)) {
      EXPECT_EQ(fixed, s);
    }
  }
  EXPECT_GT(valid, 300);  // both outcomes were exercised (547 of 20000 are valid)
}

TEST(JsonText, Utf8RejectsOverlongSurrogatesAndBeyondU10FFFF) {
  EXPECT_TRUE(is_utf8("caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x99\x82"));
  for (const char* bad :
       {"\xc0\x80", "\xe0\x80\xaf", "\xed\xa0\x80", "\xf4\x90\x80\x80", "\xe2\x82", "\xff"})
    EXPECT_FALSE(is_utf8(bad)) << testing::PrintToString(std::string(bad));
  EXPECT_EQ(utf8_lossy("a\xffz"), "a\xef\xbf\xbdz");
}

TEST(JsonText, OutOfRangeNumberNamesItsPath) {
  auto r = parse_client_json(R"({"ops": [{"a": 1}, {"b": {"c": 2e308}}]})", "spec");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::invalid_spec);
  EXPECT_EQ(r.error().field, "ops[1].b.c");
  auto top = parse_client_json("-1e999", "body");
  ASSERT_FALSE(top);
  EXPECT_EQ(top.error().field, "body");
  auto bad = parse_client_json("{\"x\": \"\xff\"}", "spec");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().code, ErrorCode::parse_error);
  EXPECT_TRUE(is_utf8(bad.error().message));
}

}  // namespace
}  // namespace basso::server
