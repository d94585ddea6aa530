#pragma once
// Serial ports (USB-serial adapters, ptys) as ByteStreams, through Boost.Asio serial_port.
// 8 data bits, no parity, 1 stop bit, no flow control. Opened exclusively (TIOCEXCL plus an
// advisory flock, so a second sender — even root — cannot open the port and interleave bytes).
// Timeouts: Asio serial reads/writes have none, so each call runs the operation with a
// steady_timer that cancels it. All calls must come from one thread (the session's I/O thread).

#include <memory>
#include <string>

#include "basso/protocol/byte_stream.h"

namespace basso::protocol {

struct SerialOptions {
  unsigned baud = 115200;  // bits per second; GRBL 1.1 default 115200
  bool exclusive = true;   // TIOCEXCL + flock; refuse if another program holds the port
};

// file_not_found when the device does not exist, conflict when it is in use, io_error otherwise.
Result<std::unique_ptr<ByteStream>> open_serial_port(const std::string& path,
                                                     SerialOptions options = {});

}  // namespace basso::protocol
