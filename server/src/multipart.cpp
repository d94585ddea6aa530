#include "basso/server/multipart.h"

#include <algorithm>
#include <cctype>

namespace basso::server {
namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return out;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

// Value of `key=` in a header's parameters (quoted or bare); "" when absent.
std::string parameter(std::string_view header, std::string_view key, bool& found) {
  found = false;
  std::size_t pos = 0;
  while (pos < header.size()) {
    auto semi = header.find(';', pos);
    std::string_view item = trim(
        header.substr(pos, semi == std::string_view::npos ? std::string_view::npos : semi - pos));
    pos = semi == std::string_view::npos ? header.size() : semi + 1;
    auto eq = item.find('=');
    if (eq == std::string_view::npos || lower(trim(item.substr(0, eq))) != key) continue;
    std::string_view v = trim(item.substr(eq + 1));
    found = true;
    if (v.size() >= 2 && v.front() == '"') {
      std::string out;
      for (std::size_t i = 1; i < v.size() && v[i] != '"'; ++i) {
        if (v[i] == '\\' && i + 1 < v.size()) ++i;
        out += v[i];
      }
      return out;
    }
    return std::string(v);
  }
  return {};
}

}  // namespace

std::string media_type(std::string_view content_type) {
  return lower(trim(content_type.substr(0, content_type.find(';'))));
}

Result<std::string> multipart_boundary(std::string_view content_type) {
  bool found = false;
  std::string b =
      parameter(content_type.substr(std::min(content_type.size(), content_type.find(';'))),
                "boundary", found);
  if (!found || b.empty() || b.size() > 70)
    return fail(ErrorCode::bad_format,
                "multipart/form-data needs a boundary parameter of 1-70 characters");
  return b;
}

Result<std::vector<FormPart>> parse_multipart(std::string_view body, std::string_view boundary) {
  const std::string delimiter = "--" + std::string(boundary);
  std::vector<FormPart> parts;
  std::size_t pos = body.find(delimiter);
  if (pos == std::string_view::npos)
    return fail(ErrorCode::bad_format, "multipart body does not start with its boundary");
  for (;;) {
    pos += delimiter.size();
    if (body.substr(pos, 2) == "--") return parts;  // closing delimiter
    if (body.substr(pos, 2) != "\r\n")
      return fail(ErrorCode::bad_format, "malformed multipart boundary line");
    pos += 2;
    auto headers_end = body.find("\r\n\r\n", pos);
    if (headers_end == std::string_view::npos)
      return fail(ErrorCode::bad_format, "truncated multipart body: a part's headers do not end");
    FormPart part;
    std::string_view headers = body.substr(pos, headers_end - pos);
    for (std::size_t h = 0; h <= headers.size();) {
      auto eol = headers.find("\r\n", h);
      std::string_view line =
          headers.substr(h, eol == std::string_view::npos ? std::string_view::npos : eol - h);
      h = eol == std::string_view::npos ? headers.size() + 1 : eol + 2;
      auto colon = line.find(':');
      if (colon == std::string_view::npos) continue;
      std::string key = lower(trim(line.substr(0, colon)));
      std::string_view value = trim(line.substr(colon + 1));
      if (key == "content-type") part.content_type = std::string(value);
      if (key == "content-disposition") {
        bool found = false;
        part.name = parameter(value, "name", found);
        part.filename = parameter(value, "filename", part.has_filename);
      }
    }
    const std::size_t data = headers_end + 4;
    auto next = body.find("\r\n" + delimiter, data);
    if (next == std::string_view::npos)
      return fail(ErrorCode::bad_format,
                  "truncated multipart body: the closing boundary is missing");
    part.body = body.substr(data, next - data);
    parts.push_back(part);
    pos = next + 2;
  }
}

}  // namespace basso::server
