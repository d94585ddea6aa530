#include "basso/sim/grbl_faults.h"

#include <charconv>

namespace basso::sim {
namespace {

template <class T>
bool parse_number(std::string_view text, T& out) {
  auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  return ec == std::errc{} && ptr == text.data() + text.size();
}

}  // namespace

Result<void> apply_fault_spec(std::string_view spec, GrblFaults& f) {
  auto bad = [&](std::string why) {
    return fail(ErrorCode::invalid_argument,
                "fault '" + std::string(spec) + "': " + why +
                    " (forms: error@K:N alarm@K:N alarm-at-s@T:N "
                    "reset@K disconnect@K silent@K slow@MS split garble@K)");
  };
  if (spec == "split") {
    f.split_replies = true;
    return {};
  }
  auto at = spec.find('@');
  if (at == std::string_view::npos) return bad("missing '@'");
  std::string_view kind = spec.substr(0, at), rest = spec.substr(at + 1);
  std::string_view first = rest, second;
  if (auto colon = rest.find(':'); colon != std::string_view::npos) {
    first = rest.substr(0, colon);
    second = rest.substr(colon + 1);
  }
  auto line_value = [&](int& where) -> Result<void> {
    int k = 0;
    if (!parse_number(first, k) || k <= 0) return bad("line must be a positive integer");
    if (where > 0)
      return bad("given twice: only one " + std::string(kind) + " fault (already at " +
                 std::to_string(where) + ")");
    where = k;
    return {};
  };
  auto code_value = [&](int& where) -> Result<void> {
    if (second.empty()) return {};
    int n = 0;
    if (!parse_number(second, n) || n <= 0) return bad("code must be a positive integer");
    where = n;
    return {};
  };
  if (kind == "error") {
    LineErrorFault e;
    if (auto r = line_value(e.line); !r) return r;
    if (auto r = code_value(e.code); !r) return r;
    f.errors.push_back(e);
    return {};
  }
  if (kind == "garble") {
    int k = 0;
    if (auto r = line_value(k); !r) return r;
    f.garble_lines.push_back(k);
    return {};
  }
  if (kind == "alarm") {
    if (auto r = line_value(f.alarm_at_line); !r) return r;
    return code_value(f.alarm_code);
  }
  if (kind == "alarm-at-s") {
    double t = 0;
    if (!parse_number(first, t) || t < 0) return bad("time must be seconds >= 0");
    if (f.alarm_at_s >= 0) return bad("given twice: only one alarm-at-s fault");
    f.alarm_at_s = t;
    return code_value(f.alarm_code);
  }
  if (kind == "reset") return line_value(f.reset_at_line);
  if (kind == "disconnect") return line_value(f.disconnect_at_line);
  if (kind == "silent") return line_value(f.stop_answering_at_line);
  if (kind == "slow") {
    double ms = 0;
    if (!parse_number(first, ms) || ms < 0) return bad("milliseconds must be >= 0");
    f.slow_ms_per_line = ms;
    return {};
  }
  return bad("unknown fault kind '" + std::string(kind) + "'");
}

}  // namespace basso::sim
