#include "basso/protocol/grbl_reply.h"

#include <charconv>
#include <vector>

namespace basso::protocol::grbl {
namespace {

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  while (true) {
    std::size_t at = s.find(sep, start);
    parts.push_back(
        s.substr(start, at == std::string_view::npos ? std::string_view::npos : at - start));
    if (at == std::string_view::npos) break;
    start = at + 1;
  }
  return parts;
}

template <class T>
std::optional<T> number(std::string_view s) {
  T out{};
  if (s.empty()) return std::nullopt;
  if (s.front() == '+') s.remove_prefix(1);
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  if (ec != std::errc{} || ptr != s.data() + s.size()) return std::nullopt;
  return out;
}

template <class T, std::size_t N>
std::optional<std::array<T, N>> numbers(std::string_view s) {
  auto parts = split(s, ',');
  if (parts.size() < N) return std::nullopt;
  std::array<T, N> out{};
  for (std::size_t i = 0; i < N; ++i) {
    auto v = number<T>(parts[i]);
    if (!v) return std::nullopt;
    out[i] = *v;
  }
  return out;
}

MachineState parse_state(std::string_view s) {
  static constexpr std::pair<std::string_view, MachineState> names[] = {
      {"Idle", MachineState::idle},   {"Run", MachineState::run},
      {"Hold", MachineState::hold},   {"Jog", MachineState::jog},
      {"Alarm", MachineState::alarm}, {"Door", MachineState::door},
      {"Check", MachineState::check}, {"Home", MachineState::home},
      {"Sleep", MachineState::sleep}};
  for (auto [name, state] : names)
    if (s == name) return state;
  return MachineState::unknown;
}

void parse_status_field(std::string_view field, StatusReport& r) {
  auto colon = field.find(':');
  if (colon == std::string_view::npos) return;
  std::string_view key = field.substr(0, colon), value = field.substr(colon + 1);
  if (key == "MPos") {
    r.mpos = numbers<double, 3>(value);
  } else if (key == "WPos") {
    r.wpos = numbers<double, 3>(value);
  } else if (key == "WCO") {
    r.wco = numbers<double, 3>(value);
  } else if (key == "FS") {
    if (auto fs = numbers<double, 2>(value)) {
      r.feed_mm_per_min = (*fs)[0];
      r.spindle_rpm = (*fs)[1];
    }
  } else if (key == "F") {
    r.feed_mm_per_min = number<double>(value);
  } else if (key == "Bf") {
    if (auto bf = numbers<int, 2>(value)) {
      r.planner_blocks_free = (*bf)[0];
      r.rx_bytes_free = (*bf)[1];
    }
  } else if (key == "Ln") {
    r.line_number = number<long>(value);
  } else if (key == "Pn") {
    r.pins = std::string(value);
  } else if (key == "Ov") {
    r.overrides_percent = numbers<int, 3>(value);
  } else if (key == "A") {
    r.accessories = std::string(value);
  }
}

StatusReport parse_status(std::string_view body) {
  StatusReport r;
  auto fields = split(body, '|');
  std::string_view state = fields.front();
  if (auto colon = state.find(':'); colon != std::string_view::npos) {
    r.sub_state = number<int>(state.substr(colon + 1)).value_or(-1);
    state = state.substr(0, colon);
  }
  r.state = parse_state(state);
  for (std::size_t i = 1; i < fields.size(); ++i) parse_status_field(fields[i], r);
  return r;
}

}  // namespace

std::string_view to_string(MachineState state) {
  switch (state) {
    case MachineState::unknown:
      return "Unknown";
    case MachineState::idle:
      return "Idle";
    case MachineState::run:
      return "Run";
    case MachineState::hold:
      return "Hold";
    case MachineState::jog:
      return "Jog";
    case MachineState::alarm:
      return "Alarm";
    case MachineState::door:
      return "Door";
    case MachineState::check:
      return "Check";
    case MachineState::home:
      return "Home";
    case MachineState::sleep:
      return "Sleep";
  }
  return "Unknown";
}

Reply parse_reply(std::string_view line) {
  Reply r;
  r.text = std::string(line);
  if (line.empty()) {
    r.kind = ReplyKind::empty;
  } else if (line == "ok") {
    r.kind = ReplyKind::ok;
  } else if (line.starts_with("error:") || line.starts_with("ALARM:")) {
    auto code = number<int>(line.substr(6));
    if (code) {
      r.kind = line[0] == 'e' ? ReplyKind::error : ReplyKind::alarm;
      r.code = *code;
    }
  } else if (line.starts_with("Grbl ")) {
    auto rest = line.substr(5);
    r.version = std::string(rest.substr(0, rest.find(' ')));
    r.kind = ReplyKind::banner;
  } else if (line.front() == '<' && line.back() == '>' && line.size() >= 3) {
    r.kind = ReplyKind::status;
    r.status = parse_status(line.substr(1, line.size() - 2));
    if (r.status.state == MachineState::unknown) r.kind = ReplyKind::unknown;
  } else if (line.front() == '[' && line.back() == ']') {
    auto body = line.substr(1, line.size() - 2);
    auto colon = body.find(':');
    r.kind = ReplyKind::message;
    r.message_tag = std::string(body.substr(0, colon));
    if (colon != std::string_view::npos) r.message_body = std::string(body.substr(colon + 1));
  } else if (line.front() == '$' && line.find('=') != std::string_view::npos) {
    r.kind = ReplyKind::setting;
  } else if (line.front() == '>' && line.ends_with(":ok")) {
    r.kind = ReplyKind::startup_line;
  }
  return r;
}

std::optional<BufferSizes> parse_opt_message(std::string_view body) {
  auto parts = split(body, ',');
  if (parts.size() < 3) return std::nullopt;
  auto blocks = number<int>(parts[1]);
  auto rx = number<int>(parts[2]);
  if (!blocks || !rx || *blocks <= 0 || *rx <= 0) return std::nullopt;
  return BufferSizes{*blocks, *rx};
}

}  // namespace basso::protocol::grbl
