#include "resume_skipped.h"

namespace basso::cam::detail {

std::vector<std::string_view> split_lines(std::string_view text) {
  std::vector<std::string_view> lines;
  for (std::size_t start = 0; start < text.size();) {
    auto end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    lines.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return lines;
}

// The line's words sorted into a Block; nullopt for blank, comment-only and skipped lines.
std::optional<Block> block_of(std::string_view line, int number, const ReaderOptions& options) {
  auto lexed = lex_line(line, number, options);
  if (!lexed || lexed->skipped || lexed->words.empty()) return std::nullopt;
  auto block = parse_block(lexed->words, number, options);
  if (!block) return std::nullopt;
  return *block;
}

Result<SkippedLines> run_skipped_lines(const std::vector<std::string_view>& lines, int from_line,
                                       const ReaderOptions& ro) {
  struct Done {
    Block block;
    ModalState after;
    int line;
  };
  std::vector<Done> done;
  SkippedLines s;
  GcodeInterpreter in(ro);
  auto watch_plunges = [](const std::vector<Move>& moves, Point3 from, std::optional<double>& feed,
                          bool last) {
    for (const Move& m : moves) {
      if (m.kind == MoveKind::feed && m.end.x == from.x && m.end.y == from.y && m.end.z < from.z &&
          (last || !feed))
        feed = m.feed_mm_per_min;
      from = m.end;
    }
  };
  for (int n = 1; n < from_line; ++n) {
    const Point3 from = in.state().position;
    auto moves = in.execute_line(lines[static_cast<std::size_t>(n - 1)], n);
    if (!moves) return std::unexpected(moves.error());
    watch_plunges(*moves, from, s.plunge_feed, true);
    if (in.state().spindle != SpindleState::off) s.spindle_was_on = true;
    auto block = block_of(lines[static_cast<std::size_t>(n - 1)], n, ro);
    if (block) done.push_back({*block, in.state(), n});
  }
  for (std::size_t n = 1; n <= lines.size(); ++n) {  // what the whole program changes
    auto block = block_of(lines[n - 1], static_cast<int>(n), ro);
    if (!block) continue;
    s.sets_g92 |= block->non_modal == NonModal::set_offset ||
                  block->non_modal == NonModal::clear_offset || block->stop == StopCommand::end;
    s.sets_tlo |= block->axis_command == AxisCommand::tool_length;
    if (block->non_modal != NonModal::set_coordinates || static_cast<int>(n) < from_line) continue;
    const int p = static_cast<int>(block->get('P'));  // P0 after the line: any system, to be safe
    for (int k = 0; k < 6; ++k)
      for (std::size_t a = 0; a < 3; ++a)
        if ((p == 0 || p == k + 1) && block->present(static_cast<char>('X' + a)) &&
            !s.changed_work[static_cast<std::size_t>(k)][a])
          s.changed_work[static_cast<std::size_t>(k)][a] = static_cast<int>(n);
  }
  s.state = in.state();
  s.frames = program_start_frames(s.sets_g92, s.sets_tlo);
  for (const Done& d : done) follow_line(s.frames, d.block, d.after, d.line);
  for (std::size_t k = 0; k < 6; ++k)
    for (std::size_t a = 0; a < 3; ++a)
      if (s.frames.work_line[k][a]) s.changed_work[k][a] = s.frames.work_line[k][a];
  for (auto n = static_cast<std::size_t>(from_line); n <= lines.size() && !s.plunge_feed; ++n) {
    const Point3 from = in.state().position;  // no plunge before the line: the first one after it
    auto moves = in.execute_line(lines[n - 1], static_cast<int>(n));
    if (!moves) break;
    watch_plunges(*moves, from, s.plunge_feed, false);
  }
  return s;
}

}  // namespace basso::cam::detail
