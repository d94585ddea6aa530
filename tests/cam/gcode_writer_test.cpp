// G-code writers: exact text for both dialects.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <sstream>

#include "basso/cam/gcode/gcode_writer.h"
#include "basso/cam/job_spec.h"
#include "toolpath_checks.h"

namespace basso::cam {
namespace {

Tool ball3() {
  Tool t;
  t.name = "ball3";
  t.kind = ToolKind::ball;
  t.diameter_mm = 3;
  return t;
}

Move rapid(double x, double y, double z) { return {.kind = MoveKind::rapid, .end = {x, y, z}}; }
Move feed(double x, double y, double z, double f) {
  return {.kind = MoveKind::feed, .end = {x, y, z}, .feed_mm_per_min = f};
}

Toolpath small_job() {
  Operation op;
  op.name = "finish raster-x";
  op.tool = ball3();
  op.spindle_rpm = 18000;
  op.moves = {rapid(0, 0, 5),
              rapid(0, 0, 1),
              feed(0, 0, -0.5, 400),
              feed(1.25, 0, -0.5, 1500),
              feed(2.5, 0, -0.7501, 1500),
              feed(2.5, 0.5, -0.7501, 1500),
              feed(0, 0.5, -0.25, 1500),
              rapid(0, 0.5, 5)};
  Toolpath tp;
  tp.operations.push_back(op);
  return tp;
}

TEST(GcodeWriter, GrblExactText) {
  auto text = write_gcode(small_job(), {.dialect = GcodeDialect::grbl});
  ASSERT_TRUE(text) << text.error().to_string();
  EXPECT_EQ(*text,
            "G21 G90 G17 G94\n"
            "M3 S18000\n"
            "G4 P2\n"
            "G0 Z5\n"
            "X0 Y0\n"
            "Z1\n"
            "G1 Z-0.5 F400\n"
            "X1.25 F1500\n"
            "X2.5 Z-0.75\n"  // Z rounds up: never deeper than the IR
            "Y0.5\n"
            "X0 Z-0.25\n"
            "G0 Z5\n"
            "M5\n"
            "M30\n");
}

// Move::fine: G0/G1 axis words at 0.1 um (Z rounded up there), in both dialects; the others at
// 1 um; arcs keep the dialect's decimals.
TEST(GcodeWriter, FineMovesAtATenthOfAMicrometre) {
  for (GcodeDialect dialect : {GcodeDialect::grbl, GcodeDialect::linuxcnc}) {
    Operation op;
    op.tool = ball3();
    Move fine = feed(1.23456, 0, -0.12341, 1500);
    fine.fine = true;
    op.moves = {rapid(0, 0, 1), feed(0.5, 0, -0.12341, 1500), fine, feed(1.5, 0, -0.12341, 1500)};
    Toolpath tp;
    tp.operations.push_back(op);
    auto text = write_gcode(tp, {.dialect = dialect, .spindle_dwell_s = 0});
    ASSERT_TRUE(text) << text.error().to_string();
    EXPECT_NE(text->find("G1 X0.5 Z-0.123 F1500\nX1.2346 Z-0.1234\nX1.5 Z-0.123\n"),
              std::string::npos)
        << *text;
  }
}

TEST(GcodeWriter, LinuxcncExactTextWithToolChanges) {
  Toolpath tp = small_job();
  Operation rough;
  rough.name = "rough";
  rough.tool.name = "flat6";
  rough.tool_number = 2;
  rough.spindle_rpm = 16000;
  rough.moves = {rapid(1, 1, 5), feed(1, 1, -1.23456, 300), rapid(1, 1, 5)};
  tp.operations.insert(tp.operations.begin(), rough);
  auto text = write_gcode(tp, {.dialect = GcodeDialect::linuxcnc,
                               .blend_tolerance_mm = 0.01,
                               .spindle_dwell_s = 1.5,
                               .comments = true});
  ASSERT_TRUE(text) << text.error().to_string();
  EXPECT_EQ(*text,
            "G21 G90 G17 G94 G64 P0.01\n"
            "(rough: flat6)\n"
            "T2 M6\n"
            "M3 S16000\n"
            "G4 P1.5\n"
            "G0 Z5\n"
            "X1 Y1\n"
            "G1 Z-1.234 F300\n"  // G0/G1 at 3 decimals (1 um), Z rounded up
            "G0 Z5\n"
            "(finish raster-x: ball3)\n"
            "M5\n"
            "T1 M6\n"
            "M3 S18000\n"
            "G4 P1.5\n"
            "G0 X0 Y0\n"
            "Z1\n"
            "G1 Z-0.5 F400\n"
            "X1.25 F1500\n"
            "X2.5 Z-0.75\n"
            "Y0.5\n"
            "X0 Z-0.25\n"
            "G0 Z5\n"
            "M5\n"
            "M30\n");
}

TEST(GcodeWriter, GrblToolChangePausesAndNeverUsesM6) {
  Toolpath tp = small_job();
  Operation second = tp.operations[0];
  second.tool.name = "ball6";
  second.tool.diameter_mm = 6;
  second.tool_number = 2;
  tp.operations.push_back(second);
  auto text = write_gcode(tp, {.dialect = GcodeDialect::grbl, .spindle_dwell_s = 0});
  ASSERT_TRUE(text);
  EXPECT_EQ(text->find("M6"), std::string::npos);
  EXPECT_EQ(text->find("G64"), std::string::npos);
  EXPECT_NE(text->find("M5\n(tool change: T2 ball6)\nM0\nM3 S18000\nG0 Y0\n"), std::string::npos)
      << *text;
  EXPECT_EQ(text->find("G4"), std::string::npos);  // dwell 0: none
}

TEST(GcodeWriter, GrblLinesFitTheLineBuffer) {
  Toolpath tp = small_job();
  tp.operations[0].name = std::string(200, 'x');
  tp.operations[0].moves.push_back(feed(-12345.678, -23456.789, -345.678, 12345.6));
  auto text = write_gcode(tp, {.dialect = GcodeDialect::grbl, .comments = true});
  ASSERT_TRUE(text);
  std::istringstream in(*text);
  for (std::string line; std::getline(in, line);) EXPECT_LE(line.size(), 79u) << line;
}

TEST(GcodeWriter, ArcsAndDwellsAndPlanes) {
  Operation op;
  op.tool = ball3();
  op.spindle_rpm = 0;
  op.moves = {
      rapid(0, 0, 1),
      {.kind = MoveKind::arc_ccw, .end = {2, 0, 1}, .center = {1, 0, 1}, .feed_mm_per_min = 600},
      {.kind = MoveKind::arc_cw,
       .end = {2, 0, 0},
       .center = {2, 0, 0.5},
       .plane = Plane::xz,
       .feed_mm_per_min = 600},
      {.kind = MoveKind::dwell, .end = {2, 0, 0}, .dwell_s = 0.25},
      {.kind = MoveKind::pause, .end = {2, 0, 0}}};
  Toolpath tp;
  tp.operations.push_back(op);
  auto text = write_gcode(tp, {.dialect = GcodeDialect::grbl});
  ASSERT_TRUE(text) << text.error().to_string();
  EXPECT_EQ(*text,
            "G21 G90 G17 G94\n"
            "G0 Z1\n"
            "X0 Y0\n"
            "G3 X2 I1 J0 F600\n"
            "G18\n"
            "G2 Z0 I0 K-0.5\n"
            "G4 P0.25\n"
            "M0\n"
            "M5\n"
            "M30\n");
}

TEST(GcodeWriter, RejectsWhatItCannotSay) {
  Toolpath tp = small_job();
  tp.operations[0].moves[3].feed_mm_per_min = 0;
  auto no_feed = write_gcode(tp);
  ASSERT_FALSE(no_feed);
  EXPECT_EQ(no_feed.error().code, ErrorCode::invalid_argument);
  Toolpath nan = small_job();
  nan.operations[0].moves[2].end.x = std::nan("");
  EXPECT_FALSE(write_gcode(nan));
  Toolpath huge = small_job();
  huge.operations[0].moves[2].end.z = -1e300;
  EXPECT_FALSE(write_gcode(huge));
  Toolpath turns = small_job();
  turns.operations[0].moves.push_back({.kind = MoveKind::arc_cw,
                                       .end = {0, 0.5, 5},
                                       .center = {1, 0.5, 5},
                                       .turns = 3,
                                       .feed_mm_per_min = 100});
  auto grbl = write_gcode(turns, {.dialect = GcodeDialect::grbl});
  ASSERT_FALSE(grbl);
  EXPECT_EQ(grbl.error().code, ErrorCode::unsupported);
  EXPECT_TRUE(write_gcode(turns, {.dialect = GcodeDialect::linuxcnc}));
  EXPECT_FALSE(dialect_from_string("fanuc"));
  EXPECT_EQ(dialect_from_string("linuxcnc").value(), GcodeDialect::linuxcnc);
}

// Every word of a real multi-operation GRBL program is one GRBL 1.1 accepts (its g-code support
// table): no G64/G61.1/M6/canned cycles/T words; every line fits the buffer; modal words are not
// repeated on consecutive lines.
TEST(GcodeWriter, GrblProgramUsesOnlyGrblWords) {
  auto lib = load_tool_library(std::string(BASSO_SOURCE_DIR) + "/config/tools.json");
  ASSERT_TRUE(lib);
  auto job = parse_job_spec(R"({"comments": true, "operations": [
      {"strategy": "rough", "tool": "flat3.175", "entry": "ramp"},
      {"strategy": "raster-xy", "tool": "ball3", "stepover_mm": 0.8},
      {"strategy": "waterline", "tool": "taper1-10", "stepdown_mm": 0.7}]})",
                            *lib);
  ASSERT_TRUE(job) << job.error().to_string();
  auto tp = plan_job(test::random_relief(40, 50, 0.2, 3, 2.0), *job);
  ASSERT_TRUE(tp) << tp.error().to_string();
  auto text = write_gcode(*tp, gcode_options(*job));
  ASSERT_TRUE(text);
  const std::set<std::string> g_ok = {"0",  "1",  "2",  "3",  "4",  "17", "18", "19", "20", "21",
                                      "28", "30", "40", "54", "80", "90", "91", "92", "93", "94"};
  const std::set<std::string> m_ok = {"0", "1", "2", "3", "4", "5", "7", "8", "9", "30"};
  std::istringstream in(*text);
  int lines = 0;
  std::string previous_f;
  for (std::string line; std::getline(in, line); ++lines) {
    EXPECT_LE(line.size(), 79u);
    if (line.front() == '(') {
      EXPECT_EQ(line.back(), ')');
      continue;
    }
    std::istringstream words(line);
    for (std::string w; words >> w;) {
      ASSERT_FALSE(w.empty());
      const char letter = w[0];
      const std::string value = w.substr(1);
      EXPECT_NE(std::string("FGIJKMPSXYZ").find(letter), std::string::npos) << "word " << w;
      if (letter == 'G') {
        EXPECT_TRUE(g_ok.count(value)) << "GRBL rejects " << w;
      }
      if (letter == 'M') {
        EXPECT_TRUE(m_ok.count(value)) << "GRBL rejects " << w;
      }
      if (letter == 'F') {
        EXPECT_NE(value, previous_f) << "F repeated: " << line;
        previous_f = value;
      }
      if (std::string("XYZIJKF").find(letter) != std::string::npos) {
        const auto dot = value.find('.');
        if (dot != std::string::npos) {
          EXPECT_LE(value.size() - dot - 1, 3u) << w;
        }
      }
    }
  }
  EXPECT_GT(lines, 500);
  EXPECT_EQ(text->substr(0, 16), "G21 G90 G17 G94\n");
  EXPECT_EQ(text->substr(text->size() - 7), "M5\nM30\n");
}

}  // namespace
}  // namespace basso::cam
