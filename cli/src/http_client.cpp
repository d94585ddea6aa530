#include "basso/cli/http_client.h"

#include "basso/base/version.h"

#include <algorithm>
#include <random>
#include <utility>  // before Boost 1.74 asio (awaitable.hpp uses std::exchange)

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

namespace basso::cli {

namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;
using tcp = net::ip::tcp;

Result<ServerUrl> parse_server_url(const std::string& url) {
  auto bad = [&] {
    return fail(ErrorCode::invalid_argument,
                "'" + url + "' is not a server URL like http://127.0.0.1:8080");
  };
  if (!url.starts_with("http://")) return bad();
  std::string rest = url.substr(7);
  rest = rest.substr(0, rest.find('/'));
  ServerUrl out;
  out.port = 80;
  std::string port_text;
  if (!rest.empty() && rest.front() == '[') {
    auto close = rest.find(']');
    if (close == std::string::npos) return bad();
    out.host = rest.substr(1, close - 1);
    if (close + 1 < rest.size()) {
      if (rest[close + 1] != ':') return bad();
      port_text = rest.substr(close + 2);
    }
  } else {
    auto colon = rest.find(':');
    out.host = rest.substr(0, colon);
    if (colon != std::string::npos) port_text = rest.substr(colon + 1);
  }
  if (out.host.empty()) return bad();
  for (char c : out.host)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '-' && c != ':')
      return bad();
  if (!port_text.empty()) {
    if (port_text.size() > 5 || !std::all_of(port_text.begin(), port_text.end(), ::isdigit))
      return bad();
    out.port = std::stoi(port_text);
  }
  if (out.port < 1 || out.port > 65535)
    return fail(ErrorCode::invalid_argument, "bad port in " + url);
  return out;
}

std::pair<std::string, std::string> multipart_form(const std::vector<FormField>& fields) {
  std::random_device rd;
  const std::string boundary = "basso-" + std::to_string(rd()) + std::to_string(rd());
  std::string body;
  for (const auto& f : fields) {
    body += "--" + boundary + "\r\nContent-Disposition: form-data; name=\"" + f.name + "\"";
    if (!f.filename.empty()) body += "; filename=\"" + f.filename + "\"";
    body += "\r\n";
    if (!f.content_type.empty()) body += "Content-Type: " + f.content_type + "\r\n";
    body += "\r\n" + f.content + "\r\n";
  }
  body += "--" + boundary + "--\r\n";
  return {body, "multipart/form-data; boundary=" + boundary};
}

struct HttpClient::Impl {
  ServerUrl url;
  std::string token;
  net::io_context ioc;
  std::unique_ptr<beast::tcp_stream> stream;
  beast::flat_buffer buffer;

  Result<void> connect(std::chrono::milliseconds timeout) {
    stream = std::make_unique<beast::tcp_stream>(ioc);
    beast::error_code ec;
    tcp::resolver resolver(ioc);
    auto results = resolver.resolve(url.host, std::to_string(url.port), ec);
    if (ec) return fail(ErrorCode::io_error, "cannot resolve " + url.host + ": " + ec.message());
    stream->expires_after(timeout);
    stream->connect(results, ec);
    if (ec)
      return fail(ErrorCode::connection_lost, "cannot connect to http://" + url.host + ":" +
                                                  std::to_string(url.port) + ": " + ec.message() +
                                                  " (is bassod running?)");
    buffer.clear();
    return {};
  }

  Result<HttpResponse> once(http::request<http::string_body>& req) {
    beast::error_code ec;
    stream->expires_after(std::chrono::seconds(60));
    http::write(*stream, req, ec);
    if (ec) return fail(ErrorCode::connection_lost, "write: " + ec.message());
    http::response_parser<http::string_body> parser;
    parser.body_limit(1ull << 31);
    http::read(*stream, buffer, parser, ec);
    if (ec) return fail(ErrorCode::connection_lost, "read: " + ec.message());
    HttpResponse out;
    auto& res = parser.get();
    out.status = static_cast<int>(res.result_int());
    for (const auto& f : res) {
      std::string name(f.name_string());
      for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      out.headers[name] = std::string(f.value());
    }
    out.body = std::move(res.body());
    if (!res.keep_alive()) stream.reset();
    return out;
  }
};

HttpClient::HttpClient(ServerUrl url, std::string api_token) : impl_(std::make_unique<Impl>()) {
  impl_->url = std::move(url);
  impl_->token = std::move(api_token);
}
HttpClient::~HttpClient() = default;
HttpClient::HttpClient(HttpClient&&) noexcept = default;

Result<HttpResponse> HttpClient::request(
    const std::string& method, const std::string& target, const std::string& body,
    const std::string& content_type,
    const std::vector<std::pair<std::string, std::string>>& headers) {
  http::request<http::string_body> req(http::string_to_verb(method), target, 11);
  req.set(http::field::host, impl_->url.host);
  req.set(http::field::user_agent, "basso/" + std::string(version));
  if (!impl_->token.empty()) req.set(http::field::authorization, "Bearer " + impl_->token);
  if (!content_type.empty()) req.set(http::field::content_type, content_type);
  for (const auto& [k, v] : headers) req.set(k, v);
  req.body() = body;
  req.keep_alive(true);
  req.prepare_payload();
  for (int attempt = 0; attempt < 2; ++attempt) {
    const bool fresh = !impl_->stream;
    if (fresh)
      if (auto c = impl_->connect(std::chrono::seconds(5)); !c) return std::unexpected(c.error());
    auto r = impl_->once(req);
    if (r || fresh) return r;
    impl_->stream.reset();  // a kept-alive connection the server had closed: retry once
  }
  return fail(ErrorCode::connection_lost, "request failed");
}

Result<std::string> HttpClient::raw(const std::string& bytes, std::chrono::milliseconds timeout) {
  Impl fresh;
  fresh.url = impl_->url;
  if (auto c = fresh.connect(timeout); !c) return std::unexpected(c.error());
  beast::error_code ec;
  fresh.stream->expires_after(timeout);
  net::write(fresh.stream->socket(), net::buffer(bytes), ec);
  std::string out;
  char buf[4096];
  for (;;) {
    std::size_t n = fresh.stream->read_some(net::buffer(buf), ec);
    out.append(buf, n);
    if (ec) break;
  }
  return out;
}

Result<void> HttpClient::follow_events(
    const std::string& target,
    const std::function<bool(const std::string&, const std::string&)>& on_event,
    std::chrono::milliseconds timeout, const std::function<bool()>& on_open) {
  Impl s;
  s.url = impl_->url;
  if (auto c = s.connect(std::chrono::seconds(5)); !c) return std::unexpected(c.error());
  std::string req =
      "GET " + target + " HTTP/1.1\r\nHost: " + s.url.host + "\r\nAccept: text/event-stream\r\n";
  if (!impl_->token.empty()) req += "Authorization: Bearer " + impl_->token + "\r\n";
  req += "\r\n";
  beast::error_code ec;
  net::write(s.stream->socket(), net::buffer(req), ec);
  if (ec) return fail(ErrorCode::connection_lost, "write: " + ec.message());
  s.stream->expires_after(timeout);
  std::string pending;
  bool header_done = false;
  std::string type, data;
  char buf[4096];
  for (;;) {
    std::size_t n = s.stream->read_some(net::buffer(buf), ec);
    if (ec == beast::error::timeout)
      return fail(ErrorCode::timeout, "no end of the event stream in time");
    if (ec) return fail(ErrorCode::connection_lost, "event stream closed: " + ec.message());
    pending.append(buf, n);
    if (!header_done) {
      auto end = pending.find("\r\n\r\n");
      if (end == std::string::npos) continue;
      if (!pending.starts_with("HTTP/1.1 200"))
        return fail(ErrorCode::protocol_error,
                    "event stream refused: " + pending.substr(0, pending.find("\r\n")));
      pending.erase(0, end + 4);
      header_done = true;
      if (on_open && !on_open()) return {};
    }
    for (std::size_t eol; (eol = pending.find('\n')) != std::string::npos;) {
      std::string line = pending.substr(0, eol);
      pending.erase(0, eol + 1);
      if (line.empty()) {
        if (!data.empty() && !on_event(type.empty() ? "message" : type, data)) return {};
        type.clear();
        data.clear();
      } else if (line.starts_with("event: ")) {
        type = line.substr(7);
      } else if (line.starts_with("data: ")) {
        data += line.substr(6);
      }
    }
  }
}

}  // namespace basso::cli
