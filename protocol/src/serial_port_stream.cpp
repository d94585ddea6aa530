#include "basso/protocol/serial_port_stream.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <termios.h>

#include <filesystem>

#include "asio_stream.h"

namespace basso::protocol {
namespace {

namespace asio = boost::asio;

class SerialPortStream final : public ByteStream {
 public:
  SerialPortStream(std::string path, SerialOptions options)
      : path_(std::move(path)), options_(options), port_(io_) {}
  ~SerialPortStream() override { close(); }

  Result<void> open() {
    std::error_code fs_ec;
    if (!std::filesystem::exists(path_, fs_ec))
      return fail(ErrorCode::file_not_found, "no such serial device", path_);
    boost::system::error_code ec;
    port_.open(path_, ec);
    if (ec) return fail(ErrorCode::io_error, "cannot open serial port: " + ec.message(), path_);
    int fd = port_.native_handle();
    if (options_.exclusive) {
      if (::flock(fd, LOCK_EX | LOCK_NB) != 0 || ::ioctl(fd, TIOCEXCL) != 0) {
        close();
        return fail(ErrorCode::conflict, "the serial port is in use by another program", path_);
      }
    }
    using sp = asio::serial_port_base;
    port_.set_option(sp::baud_rate(options_.baud), ec);
    if (!ec) port_.set_option(sp::character_size(8), ec);
    if (!ec) port_.set_option(sp::parity(sp::parity::none), ec);
    if (!ec) port_.set_option(sp::stop_bits(sp::stop_bits::one), ec);
    if (!ec) port_.set_option(sp::flow_control(sp::flow_control::none), ec);
    if (ec) {
      close();
      return fail(ErrorCode::io_error,
                  "cannot set " + std::to_string(options_.baud) + " baud 8N1: " + ec.message(),
                  path_);
    }
    ::tcflush(fd, TCIFLUSH);  // drop bytes from before we opened
    return {};
  }

  Result<void> write(std::span<const std::byte> bytes, std::chrono::milliseconds timeout) override {
    if (!port_.is_open()) return fail(ErrorCode::connection_lost, "serial port is closed", path_);
    auto r = detail::run_with_timeout(io_, port_, timeout, [&](auto handler) {
      asio::async_write(port_, asio::buffer(bytes.data(), bytes.size()), handler);
    });
    if (r.timed_out)
      return fail(ErrorCode::timeout, "serial write did not complete in time", path_);
    if (r.ec)
      return fail(ErrorCode::connection_lost, "serial write failed: " + r.ec.message(), path_);
    return {};
  }

  Result<std::size_t> read(std::span<std::byte> buffer,
                           std::chrono::milliseconds timeout) override {
    if (!port_.is_open()) return fail(ErrorCode::connection_lost, "serial port is closed", path_);
    auto r = detail::run_with_timeout(io_, port_, timeout, [&](auto handler) {
      port_.async_read_some(asio::buffer(buffer.data(), buffer.size()), handler);
    });
    if (r.timed_out) return std::size_t{0};
    if (r.ec)
      return fail(ErrorCode::connection_lost, "serial read failed: " + r.ec.message(), path_);
    return r.bytes;
  }

  void close() override {
    boost::system::error_code ignored;
    if (port_.is_open()) port_.close(ignored);
  }

  Result<void> reopen() override {
    close();
    return open();
  }

  bool is_open() const override { return port_.is_open(); }

  std::string describe() const override { return path_ + " @ " + std::to_string(options_.baud); }

 private:
  std::string path_;
  SerialOptions options_;
  asio::io_context io_;
  asio::serial_port port_;
};

}  // namespace

Result<std::unique_ptr<ByteStream>> open_serial_port(const std::string& path,
                                                     SerialOptions options) {
  if (options.baud == 0) return fail(ErrorCode::invalid_argument, "baud rate must be positive");
  auto stream = std::make_unique<SerialPortStream>(path, options);
  if (auto ok = stream->open(); !ok) return std::unexpected(ok.error());
  return std::unique_ptr<ByteStream>(std::move(stream));
}

}  // namespace basso::protocol
