#pragma once
// A small blocking HTTP/1.1 client for the `basso` CLI clients and the tests: keep-alive requests
// and a Server-Sent Events reader. Beast stays inside http_client.cpp.

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "basso/base/error.h"

namespace basso::cli {

struct HttpResponse {
  int status = 0;
  std::map<std::string, std::string> headers;  // lower-case names
  std::string body;
  std::string header(const std::string& lower_name) const {
    auto it = headers.find(lower_name);
    return it == headers.end() ? std::string() : it->second;
  }
};

struct ServerUrl {
  std::string host = "127.0.0.1";
  int port = 8080;
};
// "http://HOST:PORT" (path ignored); invalid_argument otherwise.
Result<ServerUrl> parse_server_url(const std::string& url);

struct FormField {
  std::string name;
  std::string content;
  std::string filename;      // "" = a plain field
  std::string content_type;  // "" = none
};
// A multipart/form-data body and its Content-Type header value.
std::pair<std::string, std::string> multipart_form(const std::vector<FormField>& fields);

class HttpClient {
 public:
  HttpClient(ServerUrl url, std::string api_token = {});
  ~HttpClient();
  HttpClient(HttpClient&&) noexcept;

  // One request on the kept-alive connection (reconnects once when the server closed it).
  // connection_lost / timeout / io_error on failure; any HTTP status is a success here.
  Result<HttpResponse> request(
      const std::string& method, const std::string& target, const std::string& body = {},
      const std::string& content_type = {},
      const std::vector<std::pair<std::string, std::string>>& headers = {});
  // Sends raw bytes on a fresh connection and returns what came back until the server closed
  // or `timeout` passed (for tests of malformed requests).
  Result<std::string> raw(const std::string& bytes,
                          std::chrono::milliseconds timeout = std::chrono::seconds(5));

  // GET `target` as an event stream; calls on_open() once the stream is established (the
  // server has subscribed it: nothing published afterwards is missed) and on_event(type, data)
  // per event, until either returns false, the stream ends, or `timeout` passes (timeout error).
  Result<void> follow_events(
      const std::string& target,
      const std::function<bool(const std::string& type, const std::string& data)>& on_event,
      std::chrono::milliseconds timeout, const std::function<bool()>& on_open = {});

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace basso::cli
