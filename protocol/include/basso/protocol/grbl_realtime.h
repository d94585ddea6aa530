#pragma once
// GRBL 1.1 real-time commands: single bytes acted on the moment they arrive, never put in the RX
// line buffer and never answered with `ok` (grbl/doc/markdown/commands.md, "Real-time commands").

#include <cstdint>

namespace basso::protocol::grbl::realtime {

inline constexpr char status_query = '?';
inline constexpr char feed_hold = '!';
inline constexpr char cycle_resume = '~';
inline constexpr char soft_reset = 0x18;
inline constexpr char safety_door = static_cast<char>(0x84);
inline constexpr char jog_cancel = static_cast<char>(0x85);
inline constexpr char feed_override_reset = static_cast<char>(0x90);  // 100 %
inline constexpr char feed_override_plus_10 = static_cast<char>(0x91);
inline constexpr char feed_override_minus_10 = static_cast<char>(0x92);
inline constexpr char feed_override_plus_1 = static_cast<char>(0x93);
inline constexpr char feed_override_minus_1 = static_cast<char>(0x94);
inline constexpr char rapid_override_100 = static_cast<char>(0x95);
inline constexpr char rapid_override_50 = static_cast<char>(0x96);
inline constexpr char rapid_override_25 = static_cast<char>(0x97);
inline constexpr char spindle_override_reset = static_cast<char>(0x99);  // 100 %
inline constexpr char spindle_override_plus_10 = static_cast<char>(0x9A);
inline constexpr char spindle_override_minus_10 = static_cast<char>(0x9B);
inline constexpr char spindle_override_plus_1 = static_cast<char>(0x9C);
inline constexpr char spindle_override_minus_1 = static_cast<char>(0x9D);
inline constexpr char spindle_stop_toggle = static_cast<char>(0x9E);

// True for every byte GRBL 1.1 handles as a real-time command (`?`, `!`, `~`, 0x18, 0x80–0xFF).
constexpr bool is_realtime(char c) {
  return c == status_query || c == feed_hold || c == cycle_resume || c == soft_reset ||
         static_cast<unsigned char>(c) >= 0x80;
}

// True for the overrides basso lets an operator send while a job runs (0x90–0x9D).
constexpr bool is_override(char c) {
  auto u = static_cast<unsigned char>(c);
  return u >= 0x90 && u <= 0x9D;
}

}  // namespace basso::protocol::grbl::realtime
