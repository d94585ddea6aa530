#include "basso/protocol/tcp_stream.h"

#include <charconv>

#include "asio_stream.h"

namespace basso::protocol {
namespace {

namespace asio = boost::asio;
using asio::ip::tcp;

class TcpStream final : public ByteStream {
 public:
  TcpStream(HostPort address, std::chrono::milliseconds connect_timeout)
      : address_(std::move(address)), connect_timeout_(connect_timeout), socket_(io_) {}
  ~TcpStream() override { close(); }

  Result<void> open() {
    boost::system::error_code ec;
    tcp::resolver resolver(io_);
    auto endpoints = resolver.resolve(address_.host, std::to_string(address_.port), ec);
    if (ec)
      return fail(ErrorCode::io_error, "cannot resolve " + address_.host + ": " + ec.message());
    auto r = detail::run_with_timeout(io_, socket_, connect_timeout_, [&](auto handler) {
      asio::async_connect(
          socket_, endpoints,
          [handler](const boost::system::error_code& e, const tcp::endpoint&) { handler(e, 0); });
    });
    if (r.timed_out) {
      close();
      return fail(ErrorCode::timeout, "connecting to " + describe() + " timed out");
    }
    if (r.ec) {
      close();
      return fail(ErrorCode::io_error, "cannot connect to " + describe() + ": " + r.ec.message());
    }
    socket_.set_option(tcp::no_delay(true), ec);
    return {};
  }

  Result<void> write(std::span<const std::byte> bytes, std::chrono::milliseconds timeout) override {
    if (!socket_.is_open()) return fail(ErrorCode::connection_lost, describe() + " is closed");
    auto r = detail::run_with_timeout(io_, socket_, timeout, [&](auto handler) {
      asio::async_write(socket_, asio::buffer(bytes.data(), bytes.size()), handler);
    });
    if (r.timed_out) return fail(ErrorCode::timeout, "write to " + describe() + " timed out");
    if (r.ec) return fail(ErrorCode::connection_lost, describe() + ": " + r.ec.message());
    return {};
  }

  Result<std::size_t> read(std::span<std::byte> buffer,
                           std::chrono::milliseconds timeout) override {
    if (!socket_.is_open()) return fail(ErrorCode::connection_lost, describe() + " is closed");
    auto r = detail::run_with_timeout(io_, socket_, timeout, [&](auto handler) {
      socket_.async_read_some(asio::buffer(buffer.data(), buffer.size()), handler);
    });
    if (r.timed_out) return std::size_t{0};
    if (r.ec == asio::error::eof)
      return fail(ErrorCode::connection_lost, describe() + ": peer closed");
    if (r.ec) return fail(ErrorCode::connection_lost, describe() + ": " + r.ec.message());
    return r.bytes;
  }

  void close() override {
    boost::system::error_code ignored;
    if (socket_.is_open()) {
      socket_.shutdown(tcp::socket::shutdown_both, ignored);
      socket_.close(ignored);
    }
  }

  Result<void> reopen() override {
    close();
    return open();
  }

  bool is_open() const override { return socket_.is_open(); }

  std::string describe() const override {
    return "tcp " + address_.host + ":" + std::to_string(address_.port);
  }

 private:
  HostPort address_;
  std::chrono::milliseconds connect_timeout_;
  asio::io_context io_;
  tcp::socket socket_;
};

}  // namespace

Result<HostPort> parse_host_port(std::string_view text) {
  auto colon = text.rfind(':');
  if (colon == std::string_view::npos || colon == 0 || colon + 1 == text.size())
    return fail(ErrorCode::invalid_argument, "'" + std::string(text) + "' is not HOST:PORT");
  std::string_view host = text.substr(0, colon), port_text = text.substr(colon + 1);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']')
    host = host.substr(1, host.size() - 2);
  unsigned port = 0;
  auto [ptr, ec] = std::from_chars(port_text.data(), port_text.data() + port_text.size(), port);
  if (ec != std::errc{} || ptr != port_text.data() + port_text.size() || port == 0 || port > 65535)
    return fail(ErrorCode::invalid_argument, "'" + std::string(port_text) +
                                                 "' is not a TCP port (1–65535) in '" +
                                                 std::string(text) + "'");
  return HostPort{std::string(host), static_cast<std::uint16_t>(port)};
}

Result<std::unique_ptr<ByteStream>> connect_tcp(const HostPort& address,
                                                std::chrono::milliseconds timeout) {
  auto stream = std::make_unique<TcpStream>(address, timeout);
  if (auto ok = stream->open(); !ok) return std::unexpected(ok.error());
  return std::unique_ptr<ByteStream>(std::move(stream));
}

}  // namespace basso::protocol
