// The request side of an HTTP session (http_request.h).
#include "http_request.h"

#include <limits>

namespace basso::server {

namespace beast = boost::beast;
namespace http = beast::http;

void prepare_parser(RequestParser& parser) {
  parser.header_limit(max_header_bytes);
  parser.body_limit(std::numeric_limits<std::uint64_t>::max());
}

ApiRequest request_of(const http::request<http::string_body>& h) {
  ApiRequest r;
  r.method = std::string(h.method_string());
  r.target = std::string(h.target());
  r.content_type = std::string(h[http::field::content_type]);
  r.authorization = std::string(h[http::field::authorization]);
  r.if_none_match = std::string(h[http::field::if_none_match]);
  r.cookie = std::string(h[http::field::cookie]);
  r.origin = std::string(h[http::field::origin]);
  r.sec_fetch_site = std::string(h["Sec-Fetch-Site"]);
  r.host = std::string(h[http::field::host]);
  r.last_event_id = std::string(h["Last-Event-ID"]);
  return r;
}

bool heavy_request(const ApiRequest& r) {
  if (r.method != "POST") return false;
  const std::string path = r.target.substr(0, r.target.find('?'));
  return path == "/api/jobs" || path == "/api/uploads";
}

std::optional<ApiResponse> malformed_request(beast::error_code ec) {
  if (ec.category() != beast::http::make_error_code(http::error::bad_method).category())
    return std::nullopt;
  int status = 400;
  ErrorCode code = ErrorCode::parse_error;
  std::string what;
  switch (static_cast<http::error>(ec.value())) {
    case http::error::header_limit:
      status = 431;
      code = ErrorCode::too_large;
      what = "request header over the limit of " + std::to_string(max_header_bytes) + " bytes";
      break;
    case http::error::bad_content_length:
      what = "bad Content-Length header";
      break;
    case http::error::bad_transfer_encoding:
      what = "bad Transfer-Encoding header";
      break;
    case http::error::bad_chunk:
    case http::error::bad_chunk_extension:
      what = "bad chunk size line in a chunked body";
      break;
    case http::error::bad_line_ending:
    case http::error::bad_method:
    case http::error::bad_target:
    case http::error::bad_version:
    case http::error::bad_field:
    case http::error::bad_value:
    case http::error::bad_obs_fold:
      what = "malformed request header";
      break;
    default:
      return std::nullopt;  // end_of_stream, partial_message: the client went away
  }
  auto r = Api::error(Error{code, what + " (" + ec.message() + ")"}, status);
  r.close = true;
  return r;
}

}  // namespace basso::server
