#pragma once
// TCP client links as ByteStreams: serial-over-network bridges (ser2net, ESP32 bridges) and the
// simulators. TCP_NODELAY is set — GRBL replies are a few bytes and latency is throughput here.

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "basso/protocol/byte_stream.h"

namespace basso::protocol {

struct HostPort {
  std::string host;
  std::uint16_t port = 0;
};

// "host:port" or "[v6addr]:port"; invalid_argument naming the text otherwise.
Result<HostPort> parse_host_port(std::string_view text);

// io_error when the connection is refused, timeout past `timeout`.
Result<std::unique_ptr<ByteStream>> connect_tcp(
    const HostPort& address, std::chrono::milliseconds timeout = std::chrono::seconds(5));

}  // namespace basso::protocol
