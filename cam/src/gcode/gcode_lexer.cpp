#include "gcode/gcode_lexer.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <string>

#include "basso/base/grbl_codes.h"

namespace basso::cam::detail {
namespace {

struct Char {
  char c;
  int column;
};

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\v' || c == '\f'; }

// Parses [+-]digits[.digits] at chars[i] (GRBL read_float: no exponent, one '.').
bool read_number(const std::vector<Char>& chars, std::size_t& i, double& value) {
  std::string text;
  std::size_t j = i;
  if (j < chars.size() && (chars[j].c == '+' || chars[j].c == '-')) {
    if (chars[j].c == '-') text += '-';
    ++j;
  }
  bool digits = false, point = false;
  for (; j < chars.size(); ++j) {
    const char c = chars[j].c;
    if (std::isdigit(static_cast<unsigned char>(c))) {
      digits = true;
      text += c;
    } else if (c == '.' && !point) {
      point = true;
      text += c;
    } else {
      break;
    }
  }
  if (!digits) return false;
  if (text.back() == '.') text.pop_back();
  if (text.starts_with('.')) text.insert(text.begin(), '0');
  if (text.starts_with("-.")) text.insert(1, "0");
  auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size()) return false;
  i = j;
  return true;
}

}  // namespace

LineError line_error(ErrorCode code, int grbl, std::string message, const ReaderOptions& options,
                     int line, int column) {
  Error e{code, std::move(message), options.file, line, column, {}};
  return {std::move(e), grbl};
}

std::expected<LexedLine, LineError> lex_line(std::string_view line, int line_number,
                                             const ReaderOptions& options) {
  while (!line.empty() && (line.back() == '\r' || line.back() == '\n')) line.remove_suffix(1);
  const bool grbl = options.dialect == GcodeDialect::grbl;
  const int limit = options.max_line_length > 0 ? options.max_line_length : (grbl ? 79 : 255);
  auto fail_at = [&](ErrorCode code, int grbl_number, std::string message, int column) {
    return std::unexpected(
        line_error(code, grbl_number, std::move(message), options, line_number, column));
  };
  if (!grbl && static_cast<int>(line.size()) > limit)
    return fail_at(ErrorCode::too_large, grbl::line_overflow,
                   "line is " + std::to_string(line.size()) + " characters long; the limit is " +
                       std::to_string(limit),
                   limit + 1);

  // Keep the significant characters with their columns.
  std::vector<Char> chars;
  chars.reserve(line.size());
  LexedLine out;
  bool first = true;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    const int column = static_cast<int>(i) + 1;
    if (is_blank(c)) continue;
    if (c == '(') {
      const auto close = line.find(')', i + 1);
      if (close == std::string_view::npos) {
        if (grbl) break;  // GRBL drops everything after an unclosed '('
        return fail_at(ErrorCode::parse_error, grbl::expected_command_letter,
                       "comment opened with '(' is not closed on this line", column);
      }
      const auto nested = line.find('(', i + 1);
      if (!grbl && nested < close)
        return fail_at(ErrorCode::parse_error, grbl::expected_command_letter,
                       "nested '(' inside a comment", static_cast<int>(nested) + 1);
      i = close;
      continue;
    }
    if (c == ';') break;
    if (first && c == '/') {  // block delete
      first = false;
      if (!grbl && options.block_delete) {
        out.skipped = true;
        return out;
      }
      continue;  // GRBL ignores the character and runs the block
    }
    if (first && c == '%' && !grbl) {
      // A '%' line (program start/end marker) carries nothing else but a comment.
      for (std::size_t j = i + 1; j < line.size(); ++j) {
        if (is_blank(line[j])) continue;
        if (line[j] == '(' || line[j] == ';') break;
        return fail_at(ErrorCode::parse_error, grbl::expected_command_letter,
                       "a '%' line must not carry anything else", static_cast<int>(j) + 1);
      }
      out.skipped = true;
      return out;
    }
    first = false;
    chars.push_back({static_cast<char>(std::toupper(static_cast<unsigned char>(c))), column});
  }
  if (grbl && static_cast<int>(chars.size()) > limit)
    return fail_at(ErrorCode::too_large, grbl::line_overflow,
                   "line has " + std::to_string(chars.size()) +
                       " characters without spaces and comments; GRBL takes at most " +
                       std::to_string(limit),
                   chars[static_cast<std::size_t>(limit)].column);

  for (std::size_t i = 0; i < chars.size();) {
    const Char letter = chars[i];
    if (letter.c < 'A' || letter.c > 'Z')
      return fail_at(ErrorCode::parse_error, grbl::expected_command_letter,
                     std::string("expected a word letter (A-Z), found '") + letter.c + "'",
                     letter.column);
    ++i;
    Word word{letter.c, 0.0, letter.column};
    if (!read_number(chars, i, word.value))
      return fail_at(ErrorCode::parse_error, grbl::bad_number_format,
                     std::string("word '") + letter.c + "' needs a number after it", letter.column);
    // Beyond any machine or line number; keeps every later integer conversion defined.
    if (std::abs(word.value) > 1e9)
      return fail_at(
          ErrorCode::parse_error, grbl::bad_number_format,
          std::string("the number after '") + letter.c + "' is out of range (|value| <= 1e9)",
          letter.column);
    out.words.push_back(word);
  }
  return out;
}

}  // namespace basso::cam::detail
