#pragma once
// GRBL 1.1 replies parsed into data: `ok`, `error:N`, `ALARM:N`, the welcome banner, status
// reports `<Idle|MPos:...|FS:...>`, push messages `[MSG:...]`, `[OPT:...]`, settings `$N=V`.
// Source: grbl/doc/markdown/interface.md (GRBL 1.1 "Interface" document).

#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace basso::protocol::grbl {

// Machine state from a status report. Hold and Door carry a sub-state (Hold:0 = hold complete,
// Hold:1 = decelerating; Door:0..3, see interface.md).
enum class MachineState { unknown, idle, run, hold, jog, alarm, door, check, home, sleep };

std::string_view to_string(MachineState state);

// One `<...>` status report. Fields GRBL did not send keep their "absent" value; only one of
// MPos/WPos is sent per report (mask $10), WCO only every 10–30 reports.
struct StatusReport {
  MachineState state = MachineState::unknown;
  int sub_state = -1;                         // Hold:n / Door:n, -1 when absent
  std::optional<std::array<double, 3>> mpos;  // machine position, mm
  std::optional<std::array<double, 3>> wpos;  // work position, mm
  std::optional<std::array<double, 3>> wco;   // work coordinate offset, mm (WPos = MPos − WCO)
  std::optional<double> feed_mm_per_min;      // FS:/F: current feed
  std::optional<double> spindle_rpm;          // FS: current spindle speed
  std::optional<int> planner_blocks_free;     // Bf:blocks,bytes
  std::optional<int> rx_bytes_free;
  std::optional<long> line_number;                      // Ln: (N word of the executing block)
  std::string pins;                                     // Pn: e.g. "XYZPDHRS", empty when none
  std::optional<std::array<int, 3>> overrides_percent;  // Ov:feed,rapid,spindle
  std::string accessories;                              // A: e.g. "SFM"
};

enum class ReplyKind {
  empty,         // a blank line (GRBL sends none, but bridges may)
  ok,            // `ok`
  error,         // `error:N`
  alarm,         // `ALARM:N`
  banner,        // `Grbl 1.1h ['$' for help]` — the controller (re)started
  status,        // `<...>` status report
  message,       // `[MSG:...]`, `[GC:...]`, `[OPT:...]`, `[VER:...]`, `[echo:...]`, `[HLP:...]`
  setting,       // `$N=value` (answer to `$$`) or `$N=line` (startup blocks, `$N`)
  startup_line,  // `>G54:ok` — a startup block was executed
  unknown,       // none of the above: a garbled or foreign reply
};

struct Reply {
  ReplyKind kind = ReplyKind::unknown;
  std::string text;          // the line without its line ending
  int code = 0;              // N for error:N / ALARM:N
  std::string version;       // banner: "1.1h"
  std::string message_tag;   // message: "MSG", "OPT", "VER", ...
  std::string message_body;  // message: text after "TAG:" without the closing ']'
  StatusReport status;       // kind == status
};

// Parses one complete reply line (without "\r\n"). Never fails: what it cannot read is `unknown`
// (or a status report with what could be read when a field is malformed is still `status`).
Reply parse_reply(std::string_view line);

// From `[OPT:V,15,128]`: planner blocks and RX buffer bytes. nullopt when the body has fewer than
// three comma-separated fields or the numbers do not parse (GRBL before 1.1f omits them).
struct BufferSizes {
  int planner_blocks = 15;
  int rx_buffer_bytes = 128;
};
std::optional<BufferSizes> parse_opt_message(std::string_view body);

}  // namespace basso::protocol::grbl
