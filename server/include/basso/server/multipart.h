#pragma once
// multipart/form-data (RFC 7578) parsing for uploads.

#include <string>
#include <string_view>
#include <vector>

#include "basso/base/error.h"

namespace basso::server {

struct FormPart {
  std::string name;      // form field name (Content-Disposition name=)
  std::string filename;  // client file name as sent — NEVER used as a path
  bool has_filename = false;
  std::string content_type;  // "" when the part gave none
  std::string_view body;     // view into the request body
};

// The boundary parameter of a multipart/form-data Content-Type; bad_format when absent.
Result<std::string> multipart_boundary(std::string_view content_type);
// Splits `body`; bad_format for a missing opening boundary, a part without headers end, or a
// body that ends before the closing `--boundary--` (truncated upload).
Result<std::vector<FormPart>> parse_multipart(std::string_view body, std::string_view boundary);

// The media type of a Content-Type header, lower-cased and without parameters.
std::string media_type(std::string_view content_type);

}  // namespace basso::server
