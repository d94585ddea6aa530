#pragma once
// The basso Modbus line-streaming protocol, version 1: the register map shared by the master
// (modbus_streamer.h, modbus_master.h) and the simulated controller (basso/sim/modbus_simulator.h).
// docs/modbus.md is the normative description, with tables and sequence diagrams; this header is
// its code form. Addresses are 0-based PDU addresses (a stock tool's "register 1" is address 0).
//
//   holding 0..31    status block (read-only; writes are answered ILLEGAL DATA ADDRESS)
//   input   0..31    the same status block, mirrored, for tools that read input registers
//   holding 32..33   command: [command_sequence, command_code] — executed once per new sequence
//   holding 64..     the slot ring: slot_count slots of 2 + 40 registers
//                    [line_sequence, length_chars, payload (2 chars per register, high byte first)]
//
// 32-bit values use two registers, high word first (Modbus "big-endian word order": mbpoll -B).

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "basso/base/error.h"

namespace basso::protocol::modbus {

inline constexpr std::uint16_t kMagic = 0x4253;  // "BS"
inline constexpr std::uint16_t kProtocolVersion = 1;

// Status block register addresses (holding and input registers).
enum StatusRegister : std::uint16_t {
  reg_magic = 0,               // 0x4253
  reg_version = 1,             // protocol version, 1
  reg_slot_count = 2,          // ring size N (a power of two, 1..64)
  reg_slot_payload_chars = 3,  // payload capacity of one slot, characters (80)
  reg_slot_base = 4,           // holding address of slot 0 (64)
  reg_next_sequence = 5,       // the line sequence number the controller takes next (mod 2^16)
  reg_free_slots = 6,          // lines the controller can take now (N - queued)
  reg_state = 7,               // ControllerState
  reg_error_code = 8,          // GRBL-style error number of the failed line, 0 = none
  reg_error_sequence = 9,      // sequence number of the failed line (valid when error_code != 0)
  reg_alarm_code = 10,         // GRBL-style alarm number, 0 = none
  reg_executed_hi = 11,        // lines executed since power-on, 32-bit
  reg_executed_lo = 12,
  reg_accepted_hi = 13,  // lines taken from the ring since power-on, 32-bit
  reg_accepted_lo = 14,
  reg_position_x_hi = 15,  // machine position, signed 32-bit micrometres
  reg_position_x_lo = 16,
  reg_position_y_hi = 17,
  reg_position_y_lo = 18,
  reg_position_z_hi = 19,
  reg_position_z_lo = 20,
  reg_feed_mm_per_min = 21,  // current programmed feed, mm/min (saturated at 65535)
  reg_command_ack = 22,      // command_sequence of the last command executed
  reg_reset_count = 23,      // soft resets since power-on (a change mid-job = job failed)
  reg_stale_writes = 24,     // slot writes ignored because their sequence was already taken
  reg_protocol_errors = 25,  // slot writes refused (sequence out of window, bad length)
  reg_unit_id = 26,          // the controller's unit id
};
inline constexpr std::uint16_t kStatusAddress = 0;
inline constexpr std::uint16_t kStatusCount = 32;
inline constexpr std::uint16_t kCommandAddress = 32;  // [command_sequence, command_code]
inline constexpr std::uint16_t kSlotBase = 64;
inline constexpr std::uint16_t kSlotHeaderRegisters = 2;    // [sequence, length]
inline constexpr std::uint16_t kSlotPayloadRegisters = 40;  // 80 characters
inline constexpr std::uint16_t kSlotRegisters = kSlotHeaderRegisters + kSlotPayloadRegisters;
inline constexpr std::uint16_t kSlotPayloadChars = 2 * kSlotPayloadRegisters;
inline constexpr std::uint16_t kDefaultSlotCount = 16;
inline constexpr std::uint16_t kMaxSlotCount = 64;
// Modbus limits (spec V1.1b3 §6.12, §6.17): FC16 writes <= 123 registers, FC23 writes <= 121 and
// reads <= 125 in one transaction.
inline constexpr std::size_t kMaxWriteRegisters = 123;
inline constexpr std::size_t kMaxWriteReadRegisters = 121;

enum class ControllerState : std::uint16_t {
  idle = 0,   // nothing queued, not moving
  run = 1,    // executing lines
  hold = 2,   // feed hold: lines are taken but not executed until resume
  error = 3,  // a line failed: nothing more executes until clear_error (skip it) or reset
  alarm = 4,  // alarm: position possibly lost; only reset leaves it
};
std::string_view to_string(ControllerState state);

enum class CommandCode : std::uint16_t {
  none = 0,
  hold = 1,         // feed hold
  resume = 2,       // cycle start after hold
  reset = 3,        // soft reset: drop queued lines, leave error/alarm, reset_count + 1
  clear_error = 4,  // continue after an error: the failed line is skipped
};

// The status block, decoded.
struct ModbusStatus {
  std::uint16_t version = kProtocolVersion;
  std::uint16_t slot_count = 0;
  std::uint16_t slot_payload_chars = 0;
  std::uint16_t slot_base = kSlotBase;
  std::uint16_t next_sequence = 0;
  std::uint16_t free_slots = 0;
  ControllerState state = ControllerState::idle;
  std::uint16_t error_code = 0;
  std::uint16_t error_sequence = 0;
  std::uint16_t alarm_code = 0;
  std::uint32_t executed_lines = 0;
  std::uint32_t accepted_lines = 0;
  std::array<std::int32_t, 3> position_um{};  // x, y, z
  std::uint16_t feed_mm_per_min = 0;
  std::uint16_t command_ack = 0;
  std::uint16_t reset_count = 0;
  std::uint16_t stale_writes = 0;
  std::uint16_t protocol_errors = 0;
  std::uint16_t unit_id = 0;

  friend bool operator==(const ModbusStatus&, const ModbusStatus&) = default;
};

using StatusRegisters = std::array<std::uint16_t, kStatusCount>;

// Status -> registers (the controller side) and back (the master side). decode_status checks the
// magic, version and geometry and says what is wrong (protocol_error).
StatusRegisters encode_status(const ModbusStatus& status);
Result<ModbusStatus> decode_status(std::span<const std::uint16_t> registers);

// One slot's registers for `line` (<= kSlotPayloadChars characters): [sequence, length, payload].
// When `trim` is true only the registers the text needs are returned (2 + ceil(length/2)), for the
// last slot of a batch; otherwise all kSlotRegisters (payload padded with zeros).
std::vector<std::uint16_t> encode_slot(std::uint16_t sequence, std::string_view line, bool trim);
// The text of a slot's payload (`length` characters from the payload registers).
std::string decode_payload(std::span<const std::uint16_t> payload, std::size_t length);

// Holding address of slot `index` (0 <= index < slot_count).
constexpr std::uint16_t slot_address(std::uint16_t index) {
  return static_cast<std::uint16_t>(kSlotBase + index * kSlotRegisters);
}
// The slot a sequence number lives in. slot_count is a power of two, so consecutive sequence
// numbers stay in consecutive slots across the 16-bit wrap.
constexpr std::uint16_t slot_of(std::uint16_t sequence, std::uint16_t slot_count) {
  return static_cast<std::uint16_t>(sequence % slot_count);
}
// (a - b) mod 2^16: how far sequence a is ahead of b.
constexpr std::uint16_t sequence_distance(std::uint16_t a, std::uint16_t b) {
  return static_cast<std::uint16_t>(a - b);
}

// 32-bit values in two registers, high word first.
constexpr std::uint32_t join_words(std::uint16_t hi, std::uint16_t lo) {
  return (static_cast<std::uint32_t>(hi) << 16) | lo;
}
constexpr std::uint16_t high_word(std::uint32_t v) { return static_cast<std::uint16_t>(v >> 16); }
constexpr std::uint16_t low_word(std::uint32_t v) { return static_cast<std::uint16_t>(v & 0xFFFF); }

}  // namespace basso::protocol::modbus
