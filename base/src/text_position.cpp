#include "basso/base/text_position.h"

namespace basso {

TextPosition text_position(std::string_view text, std::size_t byte) {
  TextPosition p;
  for (std::size_t i = 0; i + 1 < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++p.line;
      p.column = 1;
    } else {
      ++p.column;
    }
  }
  return p;
}

}  // namespace basso
