#pragma once
// The byte-stream seam: serial ports, TCP sockets and ptys all look like this to the code that
// drives them. Streamers never see it — they are state machines fed with bytes and time; the
// small driver loop that owns a ByteStream feeds them.

#include <chrono>
#include <cstddef>
#include <span>
#include <string>

#include "basso/base/error.h"

namespace basso::protocol {

class ByteStream {
 public:
  virtual ~ByteStream() = default;
  // Writes all bytes or fails (io_error / connection_lost / timeout).
  virtual Result<void> write(std::span<const std::byte> bytes,
                             std::chrono::milliseconds timeout) = 0;
  // Reads what is available, waiting up to `timeout` for the first byte. Returns 0 bytes on
  // timeout (not an error); connection_lost when the peer closed.
  virtual Result<std::size_t> read(std::span<std::byte> buffer,
                                   std::chrono::milliseconds timeout) = 0;
  virtual void close() = 0;
  // Closes (if open) and opens the same port or address again — for reconnecting after a drop.
  // Transports that cannot reopen answer unsupported.
  virtual Result<void> reopen() {
    return fail(ErrorCode::unsupported, "this link cannot be reopened");
  }
  virtual bool is_open() const = 0;
  // Human description for messages: "/dev/ttyUSB0 @ 115200", "tcp 127.0.0.1:2300".
  virtual std::string describe() const = 0;
};

}  // namespace basso::protocol
