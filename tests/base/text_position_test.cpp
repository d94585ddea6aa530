// text_position: line and column of a parser's 1-based byte offset, against a brute-force count
// on random texts, and at the edges (start, end, past the end, empty text).
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "basso/base/text_position.h"

namespace basso {
namespace {

TEST(TextPosition, EdgesOfTheText) {
  EXPECT_EQ(text_position("", 0).line, 1);
  EXPECT_EQ(text_position("", 5).column, 1);
  const std::string text = "{\n  \"a\": x\n}";
  // Byte 1 is '{' at 1:1; byte 3 is the first space of line 2.
  EXPECT_EQ(text_position(text, 1).line, 1);
  EXPECT_EQ(text_position(text, 1).column, 1);
  EXPECT_EQ(text_position(text, 3).line, 2);
  EXPECT_EQ(text_position(text, 3).column, 1);
  // 'x' is byte 10: line 2, column 8.
  ASSERT_EQ(text[9], 'x');
  EXPECT_EQ(text_position(text, 10).line, 2);
  EXPECT_EQ(text_position(text, 10).column, 8);
  // Past the end: after the last byte '}' (line 3, column 2).
  EXPECT_EQ(text_position(text, 1000).line, 3);
  EXPECT_EQ(text_position(text, 1000).column, 2);
}

TEST(TextPosition, MatchesACountOfTheLinesBeforeTheByte) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    std::string text(std::uniform_int_distribution<int>(0, 60)(rng), 'a');
    for (char& c : text) c = std::uniform_int_distribution<int>(0, 4)(rng) == 0 ? '\n' : 'a';
    for (std::size_t byte = 1; byte <= text.size(); ++byte) {
      const std::string before = text.substr(0, byte - 1);
      int line = 1;
      for (char c : before) line += c == '\n';
      const std::size_t last_newline = before.rfind('\n');
      const int column = static_cast<int>(
          last_newline == std::string::npos ? before.size() + 1 : before.size() - last_newline);
      const TextPosition at = text_position(text, byte);
      ASSERT_EQ(at.line, line) << "byte " << byte << " of '" << text << "'";
      ASSERT_EQ(at.column, column) << "byte " << byte << " of '" << text << "'";
    }
  }
}

}  // namespace
}  // namespace basso
