#pragma once
// Private: the thin libmodbus adapter under ModbusMaster. One request = an optional register
// write plus the status read; failures are classified so the master can apply its retry policy.

#include <chrono>
#include <cstdint>
#include <expected>

#include "basso/base/error.h"
#include "basso/protocol/modbus_master.h"
#include "basso/protocol/modbus_register_map.h"
#include "basso/protocol/modbus_streamer.h"

struct _modbus;

namespace basso::protocol::modbus {

struct LinkFailure {
  enum class Kind {
    timeout,     // no (or a garbled, mismatched) response: the write may have been applied
    busy,        // exception 0x05/0x06: not executed, back-pressure
    refused,     // any other exception: not executed, the request is wrong for this device
    connection,  // the connection is gone (reset, refused, closed)
  };
  Kind kind = Kind::timeout;
  Error error;
  bool maybe_written = false;  // the write part may have reached the controller
};

class ModbusLink {
 public:
  ModbusLink(ModbusEndpoint endpoint, std::chrono::milliseconds response_timeout);
  ~ModbusLink();
  ModbusLink(const ModbusLink&) = delete;
  ModbusLink& operator=(const ModbusLink&) = delete;

  Result<void> open();
  void close();
  bool is_open() const { return open_; }
  void flush();  // drop whatever a late response left in the receive buffer

  std::expected<StatusRegisters, LinkFailure> transact(const ModbusRequest& request,
                                                       bool write_and_read);
  // ADU bytes of the last transact's request and response (for link statistics).
  std::size_t last_request_bytes() const { return last_request_bytes_; }
  std::size_t last_response_bytes() const { return last_response_bytes_; }

 private:
  LinkFailure classify(int error_number, bool maybe_written) const;

  ModbusEndpoint endpoint_;
  std::chrono::milliseconds response_timeout_;
  _modbus* ctx_ = nullptr;
  bool open_ = false;
  std::size_t last_request_bytes_ = 0, last_response_bytes_ = 0;
};

}  // namespace basso::protocol::modbus
