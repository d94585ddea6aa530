#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>

#include "basso/cam/arc_geometry.h"
#include "basso/cam/gcode/gcode_interpreter.h"
#include "basso/cam/gcode/gcode_writer.h"

namespace basso::cam {
namespace {

std::vector<Move> all_moves(const Toolpath& tp) {
  std::vector<Move> out;
  for (const auto& op : tp.operations) out.insert(out.end(), op.moves.begin(), op.moves.end());
  return out;
}

void expect_point(const Point3& p, double x, double y, double z, double tol = 1e-9) {
  EXPECT_NEAR(p.x, x, tol);
  EXPECT_NEAR(p.y, y, tol);
  EXPECT_NEAR(p.z, z, tol);
}

Error read_error(std::string_view text, ReaderOptions options = {}) {
  auto r = read_gcode(text, options);
  EXPECT_FALSE(r.has_value()) << "expected an error for: " << text;
  return r ? Error{} : r.error();
}

TEST(GcodeReader, LinesRapidsFeedsAndSourceLines) {
  auto tp = read_gcode("G21 G90\nG0 X1 Y2 Z3\nG1 X4 F600\n\nY5\n");
  ASSERT_TRUE(tp) << tp.error().to_string();
  auto moves = all_moves(*tp);
  ASSERT_EQ(moves.size(), 3u);
  EXPECT_EQ(moves[0].kind, MoveKind::rapid);
  expect_point(moves[0].end, 1, 2, 3);
  EXPECT_EQ(moves[0].source_line, 2);
  EXPECT_EQ(moves[1].kind, MoveKind::feed);
  expect_point(moves[1].end, 4, 2, 3);
  EXPECT_DOUBLE_EQ(moves[1].feed_mm_per_min, 600);
  EXPECT_EQ(moves[2].kind, MoveKind::feed);  // modal G1
  expect_point(moves[2].end, 4, 5, 3);
  EXPECT_EQ(moves[2].source_line, 5);
  EXPECT_DOUBLE_EQ(tp->safe_z_mm, 3.0);
}

TEST(GcodeReader, InchesAndIncrementalAreResolvedToAbsoluteMillimetres) {
  auto tp = read_gcode("G20 G91\nG1 X1 Y-0.5 F10\nX1\nG90 G21 G0 Z2\n");
  ASSERT_TRUE(tp) << tp.error().to_string();
  auto moves = all_moves(*tp);
  ASSERT_EQ(moves.size(), 3u);
  expect_point(moves[0].end, 25.4, -12.7, 0);
  EXPECT_DOUBLE_EQ(moves[0].feed_mm_per_min, 254.0);
  expect_point(moves[1].end, 50.8, -12.7, 0);
  expect_point(moves[2].end, 50.8, -12.7, 2);
}

TEST(GcodeReader, CommentsCaseWhitespaceBlockDeleteAndPercent) {
  auto tp = read_gcode(
      "%\n(header comment)\nn10 g0 x 1 0 ( inline ) y2 ; trailing\n/G0 X99\n  G 1 X-1.5Z.5 "
      "f100\n%\n");
  ASSERT_TRUE(tp) << tp.error().to_string();
  auto moves = all_moves(*tp);
  ASSERT_EQ(moves.size(), 2u);
  expect_point(moves[0].end, 10, 2, 0);
  EXPECT_EQ(moves[0].source_line, 3);
  expect_point(moves[1].end, -1.5, 2, 0.5);
}

TEST(GcodeReader, ArcCentreFormatQuarterCircle) {
  auto tp = read_gcode("G0 X10 Y0\nG3 X0 Y10 I-10 J0 F300\nG2 X10 Y0 I0 J-10\n");
  ASSERT_TRUE(tp) << tp.error().to_string();
  auto moves = all_moves(*tp);
  ASSERT_EQ(moves.size(), 3u);
  EXPECT_EQ(moves[1].kind, MoveKind::arc_ccw);
  expect_point(moves[1].center, 0, 0, 0);
  EXPECT_NEAR(sweep_angle(moves[0].end, moves[1]), std::numbers::pi / 2, 1e-12);
  EXPECT_EQ(moves[2].kind, MoveKind::arc_cw);
  EXPECT_NEAR(sweep_angle(moves[1].end, moves[2]), -std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(arc_length(moves[0].end, moves[1]), 5 * std::numbers::pi, 1e-9);
}

TEST(GcodeReader, ArcRadiusFormatPicksTheShortOrLongArc) {
  auto tp = read_gcode("G0 X0 Y0\nG2 X10 Y0 R5 F100\nG0 X0 Y0\nG2 X10 Y10 R-10\n");
  ASSERT_TRUE(tp) << tp.error().to_string();
  auto moves = all_moves(*tp);
  expect_point(moves[1].center, 5, 0, 0, 1e-9);
  // R-10 from (0,0) to (10,10) clockwise: the long way round, centre (0, 10) (the short
  // clockwise arc would turn around (10, 0)).
  expect_point(moves[3].center, 0, 10, 0, 1e-9);
  EXPECT_NEAR(std::abs(sweep_angle(moves[2].end, moves[3])), 1.5 * std::numbers::pi, 1e-9);
}

TEST(GcodeReader, FullCircleHelixAndTurns) {
  auto tp = read_gcode("G0 X5 Y0 Z0\nG2 X5 Y0 Z-2 I-5 J0 F200\nG3 X5 Y0 I-5 P3\n");
  ASSERT_TRUE(tp) << tp.error().to_string();
  auto moves = all_moves(*tp);
  EXPECT_NEAR(sweep_angle(moves[0].end, moves[1]), -2 * std::numbers::pi, 1e-12);
  expect_point(moves[1].end, 5, 0, -2);
  EXPECT_NEAR(arc_length(moves[0].end, moves[1]), std::hypot(10 * std::numbers::pi, 2.0), 1e-9);
  EXPECT_EQ(moves[2].turns, 3);
  EXPECT_NEAR(sweep_angle(moves[1].end, moves[2]), 6 * std::numbers::pi, 1e-12);
}

TEST(GcodeReader, ArcsInXzAndYzPlanes) {
  // G18: (u, v) = (z, x). From (x=10, z=0) around the origin counter-clockwise in (z, x).
  auto tp =
      read_gcode("G0 X10 Y0 Z0\nG18 G3 X0 Z10 I-10 K0 F100\nG19 G0 Y10 Z0\nG2 Y0 Z10 J-10 K0\n");
  ASSERT_TRUE(tp) << tp.error().to_string();
  auto moves = all_moves(*tp);
  EXPECT_EQ(moves[1].plane, Plane::xz);
  expect_point(moves[1].center, 0, 0, 0);
  const Point3 mid = arc_point(moves[0].end, moves[1], 0.5);
  EXPECT_NEAR(std::hypot(mid.x, mid.z), 10.0, 1e-9);
  EXPECT_EQ(moves[3].plane, Plane::yz);
  // (u, v) = (y, z): from (10, 0) to (0, 10) clockwise is three quarters of a turn.
  EXPECT_NEAR(sweep_angle(moves[2].end, moves[3]), -1.5 * std::numbers::pi, 1e-12);
}

TEST(GcodeReader, AbsoluteArcCentresWithG90_1) {
  auto tp = read_gcode("G0 X20 Y10\nG90.1 G3 X10 Y20 I10 J10 F100\n");
  ASSERT_TRUE(tp) << tp.error().to_string();
  expect_point(all_moves(*tp)[1].center, 10, 10, 0);
}

TEST(GcodeReader, DwellPauseHomeAndProgramEnd) {
  ReaderOptions options;
  options.home = {0, 0, 50};
  auto tp = read_gcode("G0 X1 Y1\nG4 P0.5\nM0\nG28 Z10\nM30\n", options);
  ASSERT_TRUE(tp) << tp.error().to_string();
  auto moves = all_moves(*tp);
  ASSERT_EQ(moves.size(), 5u);
  EXPECT_EQ(moves[1].kind, MoveKind::dwell);
  EXPECT_DOUBLE_EQ(moves[1].dwell_s, 0.5);
  EXPECT_EQ(moves[2].kind, MoveKind::pause);
  EXPECT_EQ(moves[3].kind, MoveKind::rapid);  // the intermediate point
  expect_point(moves[3].end, 1, 1, 10);
  EXPECT_EQ(moves[4].kind, MoveKind::home);
  expect_point(moves[4].end, 0, 0, 50);
}

TEST(GcodeReader, ToolChangesAndSpindleMakeOperations) {
  auto tp = read_gcode("T1 M6\nM3 S12000\nG0 X1\nG1 X2 F100\nM5\nT2 M6\nM4 S9000\nG1 X3\n");
  ASSERT_TRUE(tp) << tp.error().to_string();
  ASSERT_EQ(tp->operations.size(), 2u);
  EXPECT_EQ(tp->operations[0].tool_number, 1);
  EXPECT_DOUBLE_EQ(tp->operations[0].spindle_rpm, 12000);
  EXPECT_TRUE(tp->operations[0].spindle_clockwise);
  EXPECT_EQ(tp->operations[0].moves.size(), 2u);
  EXPECT_EQ(tp->operations[1].tool_number, 2);
  EXPECT_DOUBLE_EQ(tp->operations[1].spindle_rpm, 9000);
  EXPECT_FALSE(tp->operations[1].spindle_clockwise);
}

// basso's GRBL programs change tools with a comment and M0 (gcode_writer.cpp): the moves after
// the M0 are the commented tool's; a plain M0, or a comment whose M0 never comes before the next
// move, changes nothing.
TEST(GcodeReader, GrblToolChangeCommentAndM0MakeOperations) {
  for (GcodeDialect dialect : {GcodeDialect::grbl, GcodeDialect::linuxcnc}) {
    ReaderOptions options;
    options.dialect = dialect;
    auto tp = read_gcode(
        "G21 G90\nM3 S18000\nG0 Z5\nG1 Z-1 F300\nG1 X5\nM5\n(tool change: T2 ball3)\nM0\n"
        "M3 S20000\nG0 Z5\nG1 X7 Z-1 F300\nM0\nG1 X8\n( Tool Change : t4 )\nG0 Z6\nM0\nG1 X9\n"
        "M0 (tool change: T3 vbit60)\nG1 X10\nM5\nM30\n",
        options);
    ASSERT_TRUE(tp) << tp.error().to_string();
    std::vector<int> numbers;
    std::vector<std::size_t> sizes;
    for (const auto& op : tp->operations)
      numbers.push_back(op.tool_number), sizes.push_back(op.moves.size());
    // T1 (M5 starts a spindle-off operation that keeps the change's M0); T2 through the plain M0
    // and the comment that a move cancelled; T3 from the M0 with the comment on its line.
    ASSERT_EQ(numbers, (std::vector<int>{1, 1, 2, 3})) << "dialect " << int(dialect);
    EXPECT_EQ(sizes, (std::vector<std::size_t>{3, 1, 8, 1}));
    EXPECT_EQ(tp->operations[1].moves.back().kind, MoveKind::pause);
    EXPECT_EQ(tp->operations[2].name, "T2");
    EXPECT_EQ(tp->operations[2].tool.name, "T2");
    EXPECT_DOUBLE_EQ(tp->operations[2].spindle_rpm, 20000);
    expect_point(tp->operations[3].moves[0].end, 10, 0, 6);
  }
  // An M6 after a manual change takes over again.
  auto tp = read_gcode("(tool change: T2)\nM0\nG0 X1\nT5 M6\nG0 X2\n");
  ASSERT_TRUE(tp) << tp.error().to_string();
  ASSERT_EQ(tp->operations.size(), 3u);
  EXPECT_EQ(tp->operations[1].tool_number, 2);
  EXPECT_EQ(tp->operations[2].tool_number, 5);
}

TEST(GcodeReader, WrittenMultiToolProgramsSplitAtTheirToolChanges) {
  Toolpath ir;
  for (int n : {1, 2}) {
    Operation op;
    op.name = n == 1 ? "rough" : "finish";
    op.tool.name = n == 1 ? "flat6" : "ball3";
    op.tool.kind = n == 1 ? ToolKind::flat : ToolKind::ball;
    op.tool_number = n;
    op.spindle_rpm = 18000;
    op.moves = {Move{MoveKind::rapid, {1.0 * n, 1, 5}},
                Move{MoveKind::feed, {1.0 * n, 1, -1}, {}, Plane::xy, 1, 300},
                Move{MoveKind::feed, {4.0 * n, 2, -1}, {}, Plane::xy, 1, 900},
                Move{MoveKind::rapid, {4.0 * n, 2, 5}}};
    ir.operations.push_back(op);
  }
  for (GcodeDialect dialect : {GcodeDialect::grbl, GcodeDialect::linuxcnc})
    for (bool comments : {false, true}) {
      GcodeOptions g;
      g.dialect = dialect;
      g.comments = comments;
      auto text = write_gcode(ir, g);
      ASSERT_TRUE(text) << text.error().to_string();
      auto back = read_gcode(*text);
      ASSERT_TRUE(back) << back.error().to_string();
      std::vector<std::vector<Move>> motion_by_tool(3);
      for (const auto& op : back->operations)
        for (const Move& m : op.moves)
          if (m.kind == MoveKind::rapid || m.kind == MoveKind::feed) {
            ASSERT_TRUE(op.tool_number == 1 || op.tool_number == 2) << *text;
            motion_by_tool[static_cast<std::size_t>(op.tool_number)].push_back(m);
          }
      for (int n : {1, 2}) {
        const auto& got = motion_by_tool[static_cast<std::size_t>(n)];
        const auto& want = ir.operations[static_cast<std::size_t>(n - 1)].moves;
        ASSERT_GE(got.size(), want.size()) << *text;
        // The moves of the tool's operation, in order (the writer may add a Z-only rapid first).
        for (std::size_t i = 0; i < want.size(); ++i)
          expect_point(got[got.size() - want.size() + i].end, want[i].end.x, want[i].end.y,
                       want[i].end.z);
      }
    }
}

TEST(GcodeReader, InterpreterStateAndFailedLinesChangeNothing) {
  GcodeInterpreter in;
  ASSERT_TRUE(in.execute_line("G20 G91 G1 X1 F10", 1));
  const ModalState before = in.state();
  auto bad = in.execute_line("G21 G90 G17 G18 X5", 2);
  ASSERT_FALSE(bad);
  EXPECT_EQ(in.state().position, before.position);
  EXPECT_TRUE(in.state().inches);
  EXPECT_FALSE(in.state().absolute);
  EXPECT_EQ(in.last_grbl_error(), 21);
  auto ok = in.execute_line("X1", 3);
  ASSERT_TRUE(ok);
  EXPECT_EQ(in.last_grbl_error(), 0);
  ASSERT_EQ(ok->size(), 1u);
  EXPECT_NEAR((*ok)[0].end.x, 50.8, 1e-12);
}

TEST(GcodeReaderErrors, UnknownWordIsReportedWithColumn) {
  Error e = read_error("G0 X1\nG1 X2 F100 E5\n");
  EXPECT_EQ(e.code, ErrorCode::unsupported);
  EXPECT_EQ(e.line, 2);
  EXPECT_EQ(e.column, 12);
  EXPECT_NE(e.message.find("E5"), std::string::npos);
  Error rotary = read_error("G0 A90\n");
  EXPECT_EQ(rotary.code, ErrorCode::unsupported);
  EXPECT_EQ(rotary.column, 4);
  EXPECT_EQ(read_error("G41 D1\n").code, ErrorCode::unsupported);
  EXPECT_EQ(read_error("G55\n").code, ErrorCode::unsupported);
}

TEST(GcodeReaderErrors, TwoWordsOfOneModalGroup) {
  Error e = read_error("G0 G80 X1 F100\n");
  EXPECT_EQ(e.code, ErrorCode::invalid_argument);
  EXPECT_EQ(e.line, 1);
  EXPECT_EQ(e.column, 4);
  EXPECT_NE(e.message.find("motion"), std::string::npos);
  // G0 G1: both take axis words, which GRBL reports first (error 24).
  EXPECT_EQ(read_error("G0 G1 X1 F100\n").column, 4);
  EXPECT_EQ(read_error("G20 G21\n").column, 5);
  EXPECT_EQ(read_error("M3 M5\n").column, 4);
}

TEST(GcodeReaderErrors, MissingFeedOnG1) {
  Error e = read_error("G0 X1\n\nG1 X2\n");
  EXPECT_EQ(e.code, ErrorCode::invalid_argument);
  EXPECT_EQ(e.line, 3);
  EXPECT_EQ(e.column, 1);
  EXPECT_NE(e.message.find("feed"), std::string::npos);
  EXPECT_EQ(read_error("G2 X1 Y1 I1\n").line, 1);
}

TEST(GcodeReaderErrors, ArcWhoseEndPointDoesNotFit) {
  // Start radius 10, end radius 10.1: over LinuxCNC's 0.1 % relative tolerance.
  Error e = read_error("G0 X10 Y0\nG3 X0 Y10.1 I-10 J0 F100\n");
  EXPECT_EQ(e.code, ErrorCode::invalid_argument);
  EXPECT_EQ(e.line, 2);
  EXPECT_NE(e.message.find("radius"), std::string::npos);
  // Within tolerance: 0.005 mm on radius 10 (0.05 %, < 0.0283 mm).
  EXPECT_TRUE(read_gcode("G0 X10 Y0\nG3 X0 Y10.005 I-10 J0 F100\n"));
  // R too small for the chord.
  Error r = read_error("G0 X0 Y0\nG2 X10 Y0 R4 F100\n");
  EXPECT_EQ(r.line, 2);
  EXPECT_EQ(r.column, 11);
  // R format cannot make a full circle.
  EXPECT_EQ(read_error("G2 X0 Y0 R5 F100\n").code, ErrorCode::invalid_argument);
}

TEST(GcodeReaderErrors, BadNumbersAndStrayCharacters) {
  Error e = read_error("G1 X F100\n");
  EXPECT_EQ(e.code, ErrorCode::parse_error);
  EXPECT_EQ(e.column, 4);
  EXPECT_EQ(read_error("G1 X1.2.3 F100\n").column, 8);
  EXPECT_EQ(read_error("G1 X1 F1e3\n").code, ErrorCode::unsupported);  // "e3" is a word E3
  EXPECT_EQ(read_error("G0 X1 (unclosed\n").code, ErrorCode::parse_error);
  EXPECT_EQ(read_error("#1=5\n").code, ErrorCode::parse_error);
  EXPECT_EQ(read_error("G0 X12345678901\n").code, ErrorCode::parse_error);  // |value| > 1e9
  EXPECT_EQ(read_error("G1 X1 F100 P99999999999\n").column, 12);
}

TEST(GcodeReaderErrors, UnusedAndRepeatedWords) {
  EXPECT_EQ(read_error("G0 X1 X2\n").column, 7);
  Error unused = read_error("G1 X1 R5 F100\n");
  EXPECT_EQ(unused.column, 7);
  EXPECT_EQ(read_error("G80 X1\n").code, ErrorCode::invalid_argument);
  EXPECT_EQ(read_error("G4\n").code, ErrorCode::invalid_argument);
}

TEST(GcodeReaderErrors, LineOverTheDialectLimit) {
  std::string line = "G0 X1 (" + std::string(300, 'a') + ")\n";
  Error e = read_error(line);
  EXPECT_EQ(e.code, ErrorCode::too_large);
  EXPECT_EQ(e.column, 256);
  ReaderOptions options;
  options.max_line_length = 10;
  EXPECT_EQ(read_error("G0 X1 Y2 Z3\n", options).column, 11);
}

TEST(GcodeReaderFile, ErrorsNameTheFile) {
  const auto path = std::filesystem::temp_directory_path() / "basso_reader_test.nc";
  {
    std::ofstream out(path);
    out << "G0 X1\nG1 X2\n";
  }
  auto r = read_gcode_file(path);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().file, path.string());
  EXPECT_EQ(r.error().line, 2);
  EXPECT_NE(r.error().to_string().find(":2:"), std::string::npos);
  std::filesystem::remove(path);
  EXPECT_EQ(read_gcode_file(path).error().code, ErrorCode::file_not_found);
}

// A random program of rapids, feeds and arcs (ends exactly on their circles) in the XY plane.
Toolpath random_toolpath(std::mt19937& rng) {
  std::uniform_real_distribution<double> pos(-40, 40), depth(-3, 0), feed(200, 3000),
      angle(0.3, 5.5);
  Toolpath tp;
  tp.operations.emplace_back();
  Operation& op = tp.operations[0];
  op.name = "random";
  op.tool.name = "ball3";
  op.spindle_rpm = 12000;
  auto& moves = op.moves;
  moves.push_back(Move{MoveKind::rapid, {pos(rng), pos(rng), 5}});
  Point3 p = moves.back().end;
  for (int i = 0; i < 60; ++i) {
    Move m;
    const int kind = i % 6;
    if (kind == 0) {
      m = Move{MoveKind::rapid, {pos(rng), pos(rng), 5}};
    } else if (kind <= 3) {
      m = Move{MoveKind::feed, {pos(rng), pos(rng), depth(rng)}};
      m.feed_mm_per_min = std::round(feed(rng));
    } else {
      m.kind = kind == 4 ? MoveKind::arc_cw : MoveKind::arc_ccw;
      const double r = 2 + std::abs(pos(rng)) / 4, a0 = angle(rng), sweep = angle(rng);
      m.center = {p.x - r * std::cos(a0), p.y - r * std::sin(a0), p.z};
      const double a1 = a0 + (m.kind == MoveKind::arc_ccw ? sweep : -sweep);
      m.end = {m.center.x + r * std::cos(a1), m.center.y + r * std::sin(a1),
               p.z + (i % 2 ? -0.5 : 0.0)};
      m.feed_mm_per_min = std::round(feed(rng));
    }
    moves.push_back(m);
    p = m.end;
  }
  return tp;
}

std::vector<Move> motion_moves(const Toolpath& tp) {
  std::vector<Move> out;
  for (const Move& m : all_moves(tp))
    if (m.kind == MoveKind::rapid || m.kind == MoveKind::feed || m.kind == MoveKind::arc_cw ||
        m.kind == MoveKind::arc_ccw)
      out.push_back(m);
  return out;
}

// `tol`: the arcs' resolution; G0/G1 axis words are written at 3 decimals (1 um) in every
// dialect, so lines come back to within 1.01e-3 mm.
void expect_round_trip(GcodeDialect dialect, GcodeDialect reader_dialect, double tol) {
  constexpr double kLinearTol = 1.01e-3;
  std::mt19937 rng(dialect == GcodeDialect::grbl ? 1 : 2);
  for (int trial = 0; trial < 10; ++trial) {
    const Toolpath ir = random_toolpath(rng);
    GcodeOptions options;
    options.dialect = dialect;
    auto text = write_gcode(ir, options);
    ASSERT_TRUE(text) << text.error().to_string();
    ReaderOptions reader;
    reader.dialect = reader_dialect;
    auto back = read_gcode(*text, reader);
    ASSERT_TRUE(back) << back.error().to_string();
    auto want = motion_moves(ir);
    auto got = motion_moves(*back);
    // The writer reaches the first rapid's point Z first, then in XY: one extra rapid.
    ASSERT_GE(got.size(), want.size());
    got.erase(got.begin(), got.begin() + static_cast<std::ptrdiff_t>(got.size() - want.size()));
    for (std::size_t i = 0; i < want.size(); ++i) {
      SCOPED_TRACE("trial " + std::to_string(trial) + " move " + std::to_string(i));
      EXPECT_EQ(got[i].kind, want[i].kind);
      const bool arc = want[i].kind == MoveKind::arc_cw || want[i].kind == MoveKind::arc_ccw;
      const double end_tol = arc ? tol : kLinearTol;
      expect_point(got[i].end, want[i].end.x, want[i].end.y, want[i].end.z, end_tol);
      if (want[i].kind == MoveKind::feed || want[i].kind == MoveKind::arc_cw ||
          want[i].kind == MoveKind::arc_ccw) {
        EXPECT_NEAR(got[i].feed_mm_per_min, want[i].feed_mm_per_min, 1e-9);
      }
      if (want[i].kind == MoveKind::arc_cw || want[i].kind == MoveKind::arc_ccw) {
        EXPECT_NEAR(got[i].center.x, want[i].center.x, 2 * tol);
        EXPECT_NEAR(got[i].center.y, want[i].center.y, 2 * tol);
        const Point3 start = i > 0 ? want[i - 1].end : want[i].end;
        EXPECT_NEAR(sweep_angle(got[i - 1].end, got[i]), sweep_angle(start, want[i]), 1e-2);
      }
    }
  }
}

TEST(GcodeRoundTrip, WriterThenReaderGivesTheIrBackGrbl) {
  expect_round_trip(GcodeDialect::grbl, GcodeDialect::grbl, 1.01e-3);
}

TEST(GcodeRoundTrip, WriterThenReaderGivesTheIrBackLinuxcnc) {
  expect_round_trip(GcodeDialect::linuxcnc, GcodeDialect::linuxcnc, 1.01e-4);
}

}  // namespace
}  // namespace basso::cam
