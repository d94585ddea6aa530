#pragma once
// The Modbus master: drives a ModbusStreamer (modbus_streamer.h) over libmodbus, Modbus TCP or
// RTU. It owns the link and the retry policy; the protocol logic stays in the streamer.
//
// Failure policy (docs/modbus.md, "Retries"):
//  - a response timeout (or a garbled / mismatched response): the write may or may not have been
//    applied — flush, back off (backoff_initial doubling to backoff_max) and let the streamer plan
//    again from the last status; idempotent slot writes make that safe. After
//    reconnect_after_timeouts timeouts in a row the link is closed and opened again.
//  - connection refused / reset: reconnect with the same backoff.
//  - exception 0x05 ACKNOWLEDGE or 0x06 SERVER DEVICE BUSY: back-pressure, not failure — the
//    request was not executed; wait (same backoff) and ask again, for up to busy_limit in a row.
//  - any other exception (illegal address/value, device failure): the job failed.
//  - max_attempts failed transactions in a row: the job is interrupted (the streamer records the
//    last line the controller took).

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "basso/base/error.h"
#include "basso/protocol/modbus_register_map.h"
#include "basso/protocol/modbus_streamer.h"
#include "basso/protocol/stream_program.h"
#include "basso/protocol/stream_progress.h"

namespace basso::protocol::modbus {

struct ModbusEndpoint {
  enum class Transport { tcp, rtu };
  Transport transport = Transport::tcp;
  std::string host = "127.0.0.1";  // TCP: host name or address
  int port = 502;                  // TCP port, 1..65535 (Modbus/TCP: 502)
  std::string device;              // RTU: serial device (/dev/ttyUSB0, a pty)
  int baud = 115200;               // RTU bits per second
  char parity = 'N';               // RTU: 'N', 'E' or 'O'
  int data_bits = 8;               // RTU: 7 or 8
  int stop_bits = 1;               // RTU: 1 or 2
  int unit_id = 1;                 // Modbus unit (slave) id, 1..247 (TCP: 0..255)

  std::string describe() const;  // "modbus-tcp 127.0.0.1:1502 unit 1"
};

// "host:port" (port 1..65535) -> a TCP endpoint; the error names the text.
Result<ModbusEndpoint> parse_modbus_tcp_endpoint(std::string_view host_port, int unit_id = 1);
// A serial device -> an RTU endpoint (8N1 unless changed).
ModbusEndpoint modbus_rtu_endpoint(std::string device, int baud = 115200, int unit_id = 1);

struct ModbusMasterOptions {
  ModbusEndpoint endpoint;
  // How long to wait for a response, ms (default 100, 1..60000). Loopback answers in < 1 ms.
  std::chrono::milliseconds response_timeout{100};
  // Failed transactions in a row (timeouts, connection errors) before the job is interrupted;
  // default 12, >= 1.
  int max_attempts = 12;
  // Backoff between retries: starts at backoff_initial, doubles up to backoff_max (ms).
  std::chrono::milliseconds backoff_initial{1};
  std::chrono::milliseconds backoff_max{200};
  // Timeouts in a row after which the link is closed and reopened (default 3).
  int reconnect_after_timeouts = 3;
  // How long busy/acknowledge exceptions in a row are tolerated before the job is interrupted
  // (default 30 s).
  std::chrono::milliseconds busy_limit{30000};
  // Status poll period while there is nothing to write (ring full, draining), ms (default 2).
  std::chrono::milliseconds poll_interval{2};
  // true: stream() returns when the controller rejects a line (state paused_error), leaving the
  // decision to the caller; false: it waits for continue_after_error() or abort() from another
  // thread.
  bool return_on_error = true;
  ModbusStreamOptions stream;
};

struct ModbusLinkStats {
  std::uint64_t transactions = 0;    // requests answered normally
  std::uint64_t timeouts = 0;        // responses that never came (or came garbled)
  std::uint64_t busy_responses = 0;  // exceptions 0x05/0x06 (back-pressure)
  std::uint64_t exceptions = 0;      // other exception responses
  std::uint64_t reconnects = 0;      // link closed and reopened
  std::uint64_t registers_written = 0;
  std::uint64_t request_bytes = 0;   // ADU bytes sent (MBAP/CRC included), retries included
  std::uint64_t response_bytes = 0;  // ADU bytes of the answered requests
};

struct ModbusStreamReport {
  StreamProgress progress;  // state, counters, fault (shared with the GRBL streamer)
  ModbusLinkStats link;
  ModbusStatus final_status;  // the last status read
  std::size_t lines_executed = 0;
  std::uint64_t lines_rewritten = 0;  // lines written more than once (retries)
  double elapsed_seconds = 0;
  double lines_per_second = 0;  // lines acknowledged / elapsed
};

class ModbusLink;  // libmodbus, private

class ModbusMaster {
 public:
  explicit ModbusMaster(ModbusMasterOptions options);
  ~ModbusMaster();
  ModbusMaster(const ModbusMaster&) = delete;
  ModbusMaster& operator=(const ModbusMaster&) = delete;

  // Opens the link (with the retry policy) and reads the status block once.
  Result<ModbusStatus> connect();
  Result<ModbusStatus> read_status();
  // A command outside a job (e.g. reset an alarm): written once per call, acknowledged by the
  // controller's command_ack.
  Result<ModbusStatus> send_command(CommandCode code);

  using ProgressCallback = std::function<void(const StreamProgress&)>;
  // Streams the program until done, failed, interrupted or aborted (or paused_error, see
  // return_on_error). Connects first when needed. The Result fails only for a bad argument;
  // job outcomes are in report.progress.state and .fault.
  Result<ModbusStreamReport> stream(StreamProgram program, ProgressCallback on_progress = {});

  // Operator requests, thread-safe, taken by the running stream() at its next transaction.
  void hold();
  void resume();
  void continue_after_error();
  void abort();

  const ModbusLinkStats& stats() const { return stats_; }

 private:
  enum class Operator { hold, resume, continue_after_error, abort };
  void apply_operator_requests(ModbusStreamer& streamer);
  // `on_attempt` runs before every (re)send of the request.
  Result<StatusRegisters> perform(const ModbusRequest& request, bool* refused,
                                  const std::function<void()>& on_attempt = {});
  Result<void> ensure_connected();

  ModbusMasterOptions options_;
  std::unique_ptr<ModbusLink> link_;
  ModbusLinkStats stats_;
  std::mutex operator_mutex_;
  std::vector<Operator> operator_requests_;
};

}  // namespace basso::protocol::modbus
