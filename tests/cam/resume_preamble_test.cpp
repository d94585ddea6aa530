// Resume-from-line preambles, checked with the interpreter: a controller with the operator's setup
// runs the program to the line; another one — same setup, the tool somewhere else, offsets the
// program changed left stale — runs the preamble and the rest. The rest must move exactly as in
// the first run, and the preamble must retract first and plunge to the line's start point.
#include "basso/cam/gcode/resume_preamble.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace basso::cam {
namespace {

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start < text.size()) {
    auto end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    out.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

// The operator's stored offsets (as in EEPROM): the same for the first run and the resume.
const std::vector<std::string> kOperatorSetup = {
    "G10 L2 P1 X3 Y-4 Z-20", "G10 L2 P2 X50 Y60 Z-25",   "G10 L2 P3 X-30 Y10 Z-18",
    "G10 L2 P4 X7 Y7 Z-7",   "G10 L2 P5 X-70 Y-80 Z-30", "G10 L2 P6 X1 Y2 Z-3"};

struct Resumed {
  ResumePreamble preamble;
  std::vector<Move> preamble_moves, rest;   // of the resumed run
  std::vector<Move> original_rest;          // lines from_line.. of the first run
  std::vector<ModalState> preamble_states;  // after each preamble block
};

bool near(double a, double b) { return std::abs(a - b) < 2e-6; }
bool near(const Point3& a, const Point3& b) {
  return near(a.x, b.x) && near(a.y, b.y) && near(a.z, b.z);
}

void run_lines(GcodeInterpreter& in, const std::vector<std::string>& lines,
               std::vector<Move>* moves, std::vector<ModalState>* states = nullptr) {
  for (const auto& l : lines) {
    auto r = in.execute_line(l, 1);
    ASSERT_TRUE(r) << l << ": " << r.error().to_string();
    if (moves) moves->insert(moves->end(), r->begin(), r->end());
    if (states) states->push_back(in.state());
  }
}

// `stale`: blocks a resume may find on the controller (offsets the program had changed).
Resumed resume(const std::string& program, int from_line, std::vector<std::string> stale = {},
               GcodeDialect dialect = GcodeDialect::grbl) {
  Resumed out;
  const auto lines = lines_of(program);
  ReaderOptions ro;
  ro.dialect = dialect;
  ro.home = {-5, -6, -1};   // the stored G28 position
  ro.start = {40, 41, -2};  // where the operator left the tool
  GcodeInterpreter first(ro);
  run_lines(first, kOperatorSetup, nullptr);
  run_lines(first, {lines.begin(), lines.begin() + (from_line - 1)}, nullptr);
  run_lines(first, {lines.begin() + (from_line - 1), lines.end()}, &out.original_rest);

  ResumeOptions options;
  options.dialect = dialect;
  auto p = resume_preamble(program, from_line, options);
  EXPECT_TRUE(p) << p.error().to_string();
  if (!p) return out;
  out.preamble = *p;
  ro.start = {123, 45, -6};  // the tool somewhere else, below the stock top
  GcodeInterpreter second(ro);
  run_lines(second, kOperatorSetup, nullptr);
  run_lines(second, stale, nullptr);
  run_lines(second, p->lines, &out.preamble_moves, &out.preamble_states);
  run_lines(second, {lines.begin() + (from_line - 1), lines.end()}, &out.rest);
  return out;
}

// The properties every resume must have. `at_line`: the first run's state before the line;
// `plunge_feed`: the program's plunge feed, mm/min.
void expect_exact_resume(const Resumed& r, const ModalState& at_line, double plunge_feed) {
  ASSERT_FALSE(r.preamble_moves.empty());
  const Point3 start_before_line = at_line.position;
  // Retract first: a Z-only rapid to safe Z (5 mm in the line's work coordinates) or the start
  // point's Z when higher, with the spindle off until then.
  const Move& retract = r.preamble_moves.front();
  const auto cs = static_cast<std::size_t>(at_line.coord_system);
  const double safe_z =
      5.0 + at_line.work_offsets[cs].z + at_line.g92_offset.z + at_line.tool_length_offset_mm;
  EXPECT_EQ(retract.kind, MoveKind::rapid);
  EXPECT_TRUE(near(retract.end, Point3{123, 45, std::max(safe_z, start_before_line.z)}))
      << retract.end.x << " " << retract.end.y << " " << retract.end.z;
  for (std::size_t i = 0; i < r.preamble_states.size(); ++i) {
    EXPECT_EQ(r.preamble_states[i].spindle, SpindleState::off) << r.preamble.lines[i];
    if (!(r.preamble_states[i].position == Point3{123, 45, -6})) break;  // the retract's block
  }
  // The preamble ends at the line's start point; its cutting move plunges straight down to it.
  EXPECT_TRUE(near(r.preamble_moves.back().end, start_before_line));
  std::size_t cutting = 0;
  for (const Move& m : r.preamble_moves)
    if (m.kind == MoveKind::feed) {
      ++cutting;
      EXPECT_TRUE(near(m.end, start_before_line));
      EXPECT_NEAR(m.feed_mm_per_min, plunge_feed, 1e-9);
    }
  EXPECT_LE(cutting, 1u);
  // The rest moves exactly as in the first run.
  ASSERT_EQ(r.rest.size(), r.original_rest.size());
  for (std::size_t i = 0; i < r.rest.size(); ++i) {
    const Move &a = r.rest[i], &b = r.original_rest[i];
    EXPECT_EQ(a.kind, b.kind) << "move " << i;
    EXPECT_TRUE(near(a.end, b.end))
        << "move " << i << ": " << a.end.x << " " << a.end.y << " " << a.end.z << " vs " << b.end.x
        << " " << b.end.y << " " << b.end.z;
    EXPECT_NEAR(a.feed_mm_per_min, b.feed_mm_per_min, 1e-6) << "move " << i;
    if (a.kind == MoveKind::arc_cw || a.kind == MoveKind::arc_ccw) {
      EXPECT_TRUE(near(a.center, b.center)) << "move " << i;
    }
  }
}

// The first run's state before `from_line` (operator setup applied).
ModalState state_at(const std::string& program, int from_line, GcodeDialect dialect) {
  ReaderOptions ro;
  ro.dialect = dialect;
  ro.home = {-5, -6, -1};
  ro.start = {40, 41, -2};
  GcodeInterpreter in(ro);
  for (const auto& l : kOperatorSetup) (void)in.execute_line(l, 1);
  const auto lines = lines_of(program);
  for (int i = 0; i + 1 < from_line; ++i)
    (void)in.execute_line(lines[static_cast<std::size_t>(i)], i + 1);
  return in.state();
}

void expect_resume(const std::string& program, int from_line, double plunge_feed,
                   std::vector<std::string> stale = {}, GcodeDialect dialect = GcodeDialect::grbl) {
  auto r = resume(program, from_line, std::move(stale), dialect);
  expect_exact_resume(r, state_at(program, from_line, dialect), plunge_feed);
}

Error refusal(const std::string& program, int from_line) {
  auto p = resume_preamble(program, from_line);
  EXPECT_FALSE(p) << "resume at line " << from_line << " was not refused";
  return p ? Error{} : p.error();
}

const std::string kBasic =
    "G21 G90\nM3 S18000\nG0 Z5\nG0 X10 Y20\nG1 Z-1.5 F400\nG1 X30 F1500\nY40\nG0 Z5\nM5\n";

TEST(ResumePreamble, TextRetractsThenSpindleThenAboveThenPlunges) {
  auto p = resume_preamble(kBasic, 7);
  ASSERT_TRUE(p) << p.error().to_string();
  const std::vector<std::string> want = {
      "G21 G90 G91.1 G94 G17", "G54 G0 Z5",         "M3 S18000", "G4 P2",
      "G54 G0 X30 Y20",        "G54 G1 Z-1.5 F400", "G54",       "F1500"};
  EXPECT_EQ(p->lines, want);
  expect_resume(kBasic, 7, 400);
}

TEST(ResumePreamble, PlungesAtTheProgramsPlungeFeedNotItsLastFeed) {  // issue 18 item 8
  auto p = resume_preamble(kBasic, 7);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->plunge_feed_mm_per_min, 400);
  // No plunge before the line: the program's first one after it.
  const std::string later =
      "G0 X0 Y0 Z5\nM3 S1000\nG1 X1 Z4 F999\nG0 Z5\nG1 Z-1 F250\nG1 X9 F700\n";
  auto q = resume_preamble(later, 4);
  ASSERT_TRUE(q) << q.error().to_string();
  EXPECT_EQ(q->plunge_feed_mm_per_min, 250);
}

TEST(ResumePreamble, FromLineOneHasNoPreamble) {
  auto p = resume_preamble(kBasic, 1);
  ASSERT_TRUE(p);
  EXPECT_TRUE(p->lines.empty());
}

TEST(ResumePreamble, G92BeforeTheLine) {
  const std::string program =
      "G21 G90\nM3 S10000\nG0 Z5\nG0 X10 Y10\nG92 X0 Y0\nG0 X5 Y5\nG1 Z-1 F400\nG1 X20 "
      "F1500\nY20\nG0 Z5\n";
  expect_resume(program, 9, 400, {"G92 X7 Y8 Z9"});  // a stale G92 left from the first run
  auto p = resume_preamble(program, 9);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->lines.at(1), "G92.1");
}

TEST(ResumePreamble, G10L2BeforeTheLine) {
  const std::string program =
      "G10 L2 P2 X100 Y50 Z-10\nG55\nM3 S12000\nG0 Z5\nG0 X10 Y10\nG1 Z-2 F300\nG1 X30 "
      "F1000\nY30\n";
  expect_resume(program, 8, 300, {"G10 L2 P2 X111 Y-222 Z33"});
  auto p = resume_preamble(program, 8);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->lines.at(1), "G10 L2 P2 X100 Y50 Z-10");
}

TEST(ResumePreamble, G10L20AtAMachinePositionIsTakenAgainAtTheStartPoint) {
  const std::string program =
      "G53 G0 X100 Y100 Z-5\nG10 L20 P1 X0 Y0 Z10\nM3 S9000\nG0 X5 Y5\nG1 Z-1 F200\nG1 X15 "
      "F900\nY15\n";
  expect_resume(program, 7, 200, {"G10 L2 P1 X9 Y9 Z9"});
}

TEST(ResumePreamble, G53BeforeTheLine) {
  // A machine-coordinate retract early on: the start point is in work coordinates again.
  expect_resume("G53 G0 Z-1\nG0 X10 Y10\nG0 Z3\nM3 S9000\nG1 Z-1 F250\nG1 X20 F800\nY20\n", 7, 250);
  // X and Y from a G53 move: the preamble reaches them with G53.
  const std::string machine_xy = "G53 G0 X100 Y80\nG0 Z3\nM3 S9000\nG1 Z-1 F250\nG1 Z-2\nG0 Z3\n";
  expect_resume(machine_xy, 5, 250);
  auto p = resume_preamble(machine_xy, 5);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->lines.at(4), "G53 G0 X100 Y80");
}

TEST(ResumePreamble, G28BeforeTheLine) {
  expect_resume("G28\nG0 X10 Y10 Z5\nM3 S10000\nG1 Z-1 F300\nG1 X20 F900\nY20\n", 6, 300);
}

TEST(ResumePreamble, G54ToG59BeforeTheLine) {
  for (int g = 54; g <= 59; ++g) {
    SCOPED_TRACE(g);
    const std::string program =
        "G" + std::to_string(g) + "\nM3 S10000\nG0 Z5\nG0 X10 Y10\nG1 Z-1 F300\nG1 X20 F900\nY20\n";
    expect_resume(program, 7, 300);
    auto p = resume_preamble(program, 7);
    ASSERT_TRUE(p);
    EXPECT_EQ(p->lines.at(1), "G" + std::to_string(g) + " G0 Z5");
  }
  // X/Y from G55, Z and the line in G54: each axis reached in its own frame.
  expect_resume("G55 G0 X10 Y10 Z5\nG54\nM3 S10000\nG0 Z5\nG1 Z-1 F300\nG1 Z-2\n", 6, 300);
}

TEST(ResumePreamble, G20BeforeTheLine) {
  const std::string program =
      "G20 G90\nM3 S10000\nG0 Z0.2\nG0 X1 Y1\nG1 Z-0.05 F10\nG1 X2 F40\nY2\n";
  expect_resume(program, 7, 254);
  auto p = resume_preamble(program, 7);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->lines.back(), "G20 F40");
}

TEST(ResumePreamble, G91BeforeTheLine) {
  const std::string program =
      "G21 G90\nM3 S10000\nG0 Z5\nG0 X10 Y10\nG1 Z-1 F300\nG91\nG1 X5 F900\nY5\nX-5\n";
  expect_resume(program, 9, 300);
}

TEST(ResumePreamble, ArcsAndPlanesAndToolChangeOnLinuxcnc) {
  const std::string program =
      "T2 M6\nG18\nM4 S8000\nG0 X10 Y10 Z5\nG1 Z-1 F300\nG17\nG2 X20 Y10 I5 J0 F600\nG3 X10 Y10 "
      "R5\n";
  expect_resume(program, 8, 300, {}, GcodeDialect::linuxcnc);
  ResumeOptions o;
  o.dialect = GcodeDialect::linuxcnc;
  auto p = resume_preamble(program, 8, o);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->lines.at(2), "T2 M6");  // after the retract, before the spindle
  EXPECT_EQ(p->lines.at(3), "M4 S8000");
}

TEST(ResumePreamble, RefusesWhatItCannotMakeSafe) {
  // Unknown start point: only incremental moves before the line.
  Error e = refusal("G91\nG1 X1 F100\nX1\n", 3);
  EXPECT_EQ(e.code, ErrorCode::unsupported);
  EXPECT_NE(e.message.find("before the program's first move"), std::string::npos) << e.message;
  // The start point is the controller's stored G28 position.
  e = refusal("G0 X10 Y10 Z5\nG28\nM3 S1000\nG1 X20 F900\n", 4);
  EXPECT_NE(e.message.find("G28"), std::string::npos) << e.message;
  EXPECT_EQ(e.line, 2);
  // G92 at the unknown position the program started at.
  e = refusal("G92 X0 Y0 Z0\nM3 S1000\nG1 X20 F900\n", 3);
  EXPECT_EQ(e.code, ErrorCode::unsupported);
  // G10 L20 counted from a position in the very offset it replaces.
  e = refusal("G0 X10 Y10 Z5\nG10 L20 P1 X0 Y0\nM3 S1000\nG1 Z-1 F200\nG1 X15 F900\n", 5);
  EXPECT_EQ(e.code, ErrorCode::unsupported);
  // Z from a G53 move against safe Z in work coordinates.
  e = refusal("G0 X1 Y1 Z1\nG53 G0 Z-3\nM3 S1000\nG1 X5 F100\n", 4);
  EXPECT_NE(e.message.find("safe Z"), std::string::npos) << e.message;
  // A probe's stop point; a modal arc the line continues; the spindle off below safe Z.
  EXPECT_EQ(refusal("G0 X0 Y0 Z5\nG38.2 Z-10 F100\nG1 X5 F100\n", 3).code, ErrorCode::unsupported);
  EXPECT_EQ(refusal("G0 X0 Y0 Z5\nM3 S1\nG1 Z-1 F100\nG2 X10 I5 J0\nX0 I-5 J0\n", 5).code,
            ErrorCode::unsupported);
  EXPECT_EQ(refusal("G0 X0 Y0 Z5\nM3 S1\nG1 Z-1 F100\nM5\nG1 X5\n", 5).code,
            ErrorCode::unsupported);
  EXPECT_EQ(refusal("G0 X0 Y0 Z5\nG28.1\nG1 X5 F100\n", 3).code, ErrorCode::unsupported);
  // A G10 after the line: the first run may have stored its value over the one the line needs.
  e = refusal("G0 X1 Y1 Z5\nM3 S1\nG1 Z-1 F100\nG1 X5\nG10 L2 P1 X50\nG1 X6\n", 4);
  EXPECT_EQ(e.line, 5) << e.message;
  EXPECT_NE(e.message.find("G54"), std::string::npos) << e.message;
}

TEST(ResumePreamble, RejectsBadArgumentsAndSkippedLinesThatDoNotExecute) {
  EXPECT_EQ(resume_preamble(kBasic, 0).error().code, ErrorCode::invalid_argument);
  EXPECT_EQ(resume_preamble(kBasic, 99).error().code, ErrorCode::invalid_argument);
  ResumeOptions o;
  o.safe_z_mm = std::nan("");
  EXPECT_EQ(resume_preamble(kBasic, 3, o).error().code, ErrorCode::invalid_argument);
  auto bad = resume_preamble("G0 X1 Y1 Z1\nG1 X2\nG1 X3 F100\n", 3);  // G1 without feed at line 2
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().line, 2);
}

// Random programs mixing every offset command the preamble handles; each line where a resume is
// not refused must resume exactly (the same checks as above), and most lines must resume.
// (Each refusal is one of the documented kinds; this counts only that they do not dominate.)
TEST(ResumePreamble, RandomProgramsResumeExactlyOrAreRefused) {
  std::mt19937 rng(11);
  auto r = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  int resumed = 0, refused = 0;
  for (int program_index = 0; program_index < 60; ++program_index) {
    std::string program = "G21 G90\nM3 S10000\nG0 Z5\nG0 X" + std::to_string(r(0, 50)) + " Y" +
                          std::to_string(r(0, 50)) + "\nG1 Z-1 F" + std::to_string(r(100, 400)) +
                          "\n";
    std::vector<std::string> stale;
    for (int i = 0; i < 14; ++i) {
      const int k = r(1, 6);
      int kind = r(0, 13);
      if ((kind == 4 || kind == 8) && i > 1) kind = 10;  // G10s early: later ones make earlier
      switch (kind) {                                    // lines unresumable (see above)
        case 0:
          program += "G91\n";
          break;
        case 1:
          program += "G90\n";
          break;
        case 2:
          program += r(0, 1) ? "G20\n" : "G21\n";
          break;
        case 3:
          program += "G" + std::to_string(53 + k) + "\n";
          break;
        case 4:
          program += "G10 L2 P" + std::to_string(k) + " X" + std::to_string(r(-20, 20)) + " Z" +
                     std::to_string(r(-9, 0)) + "\n";
          stale.push_back("G10 L2 P" + std::to_string(k) + " X999 Z99");  // the axes it sets
          break;
        case 5:
          program += "G92 X" + std::to_string(r(-5, 5)) + " Y" + std::to_string(r(-5, 5)) + "\n";
          stale.push_back("G92 X7 Y8 Z9");
          break;
        case 6:
          program += "G92.1\n";
          break;
        case 7:
          program += "G53 G0 Z" + std::to_string(r(-3, 0)) + "\n";
          break;
        case 8:
          program += "G10 L20 P" + std::to_string(k) + " Y" + std::to_string(r(-3, 3)) + "\n";
          stale.push_back("G10 L2 P" + std::to_string(k) + " Y-999");
          break;
        case 9:
          program += "G0 Z" + std::to_string(r(1, 5)) + "\n";
          break;
        default:
          program += "G1 X" + std::to_string(r(-9, 9)) + " Y" + std::to_string(r(-9, 9)) + " Z-" +
                     std::to_string(r(0, 2)) + " F" + std::to_string(r(500, 900)) + "\n";
      }
    }
    const int count = static_cast<int>(lines_of(program).size());
    for (int line = 2; line <= count; ++line) {
      SCOPED_TRACE(program + "resume at line " + std::to_string(line));
      auto p = resume_preamble(program, line);
      if (!p) {
        EXPECT_EQ(p.error().code, ErrorCode::unsupported) << p.error().to_string();
        ++refused;
        continue;
      }
      ++resumed;
      auto run = resume(program, line, stale);
      expect_exact_resume(run, state_at(program, line, GcodeDialect::grbl),
                          p->plunge_feed_mm_per_min);
      if (::testing::Test::HasFailure()) return;
    }
  }
  RecordProperty("resumed", resumed);
  RecordProperty("refused", refused);
  EXPECT_GT(resumed, refused) << resumed << " resumed, " << refused << " refused";
}

}  // namespace
}  // namespace basso::cam
