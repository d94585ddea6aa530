#pragma once
// The request side of an HTTP session (http_session.cpp) apart from its socket, so the fuzz
// harness of the request path (tests/fuzz, target http_request) runs the daemon's own code:
// Beast's parser with the session's limits, the header copied into an ApiRequest, the answer to a
// request that does not parse, and which requests are handled off the I/O threads.
// Private to server/src; Beast stays out of the public headers.

#include <optional>

#include <boost/beast/http/error.hpp>
#include <boost/beast/http/parser.hpp>
#include <boost/beast/http/string_body.hpp>

#include "http_api.h"

namespace basso::server {

using RequestParser = boost::beast::http::request_parser<boost::beast::http::string_body>;

// Largest request header accepted, bytes (docs/api.md: 431 past it).
inline constexpr std::uint32_t max_header_bytes = 16 * 1024;

// A parser for the next request: the header limit, and no body limit while the header is read
// (Beast would refuse a large Content-Length before Api::precheck could answer it with a JSON
// 413); the session sets Api::body_limit once the header is in.
void prepare_parser(RequestParser& parser);

// The fields of a parsed header the Api looks at.
ApiRequest request_of(const boost::beast::http::request<boost::beast::http::string_body>& h);

// The answer to a request that does not parse (a status and a JSON body naming what is wrong,
// then close), or nullopt when `ec` is no parse error (the client went away).
std::optional<ApiResponse> malformed_request(boost::beast::error_code ec);

// Requests whose handling parses and checks an upload (up to limits.max_upload_bytes): they run
// on the handler pool, never on an I/O thread.
bool heavy_request(const ApiRequest& r);

}  // namespace basso::server
