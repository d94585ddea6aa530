#include <gtest/gtest.h>

#include "basso/base/grbl_codes.h"
#include "basso/cam/gcode/grbl_check.h"

namespace basso::cam {
namespace {

// The error number GRBL 1.1 answers for `line` after `setup` (0 = accepted).
int grbl_answer(const std::string& line, const std::string& setup = "") {
  ReaderOptions options;
  options.dialect = GcodeDialect::grbl;
  GcodeInterpreter in(options);
  int n = 0;
  std::size_t pos = 0;
  while (pos < setup.size()) {
    auto end = setup.find('\n', pos);
    if (end == std::string::npos) end = setup.size();
    EXPECT_TRUE(in.execute_line(setup.substr(pos, end - pos), ++n)) << "setup line " << n;
    pos = end + 1;
  }
  auto r = in.execute_line(line, n + 1);
  EXPECT_EQ(r.has_value(), in.last_grbl_error() == 0);
  return in.last_grbl_error();
}

TEST(GrblCheck, AcceptsWhatGrblAccepts) {
  for (const char* ok : {"G0 X1",
                         "g0x1y2",
                         "G21 G90 G17 G94",
                         "G1 X1 F100 ; comment",
                         "(only a comment)",
                         "",
                         "G55",
                         "G61",
                         "G91.1",
                         "G40 G49 G80",
                         "M3 S1000",
                         "M5",
                         "M8",
                         "M9",
                         "T5",
                         "N100 G0 X1",
                         "G28",
                         "G28.1",
                         "G30",
                         "G92 X0",
                         "G92.1",
                         "G53 G0 X1",
                         "G4 P0.5",
                         "M0",
                         "M1",
                         "M2",
                         "M30",
                         "G93",
                         "G20 G0 X1"})
    EXPECT_EQ(grbl_answer(ok), 0) << ok;
}

TEST(GrblCheck, RejectsWithGrblsErrorNumbers) {
  struct Case {
    const char* line;
    int error;
  };
  const Case cases[] = {
      {"%", grbl::expected_command_letter},
      {"#1=2", grbl::expected_command_letter},
      {"G0 X", grbl::bad_number_format},
      {"F-1", grbl::negative_value},
      {"S-100", grbl::negative_value},
      {"G64", grbl::unsupported_command},
      {"G90.1", grbl::unsupported_command},
      {"G61.1", grbl::unsupported_command},
      {"M6", grbl::unsupported_command},
      {"T1 M6", grbl::unsupported_command},
      {"M7", grbl::unsupported_command},
      {"G41", grbl::unsupported_command},
      {"G0 A10", grbl::unsupported_command},
      {"G0 X1 Q1", grbl::unsupported_command},
      {"G1.5 X1", grbl::command_value_not_integer},
      {"M3.5", grbl::command_value_not_integer},
      {"G17 G18", grbl::modal_group_violation},
      {"G20 G21", grbl::modal_group_violation},
      {"M3 M5", grbl::modal_group_violation},
      {"G1 X1", grbl::undefined_feed_rate},
      {"G2 X1 Y1 I1", grbl::undefined_feed_rate},
      {"G0 G1 X1 F100", grbl::axis_command_conflict},
      {"G28 G0 X1", grbl::axis_command_conflict},
      {"G0 X1 X2", grbl::word_repeated},
      {"G92", grbl::no_axis_words},
      {"G2 F100", grbl::no_axis_words},
      {"N10000000 G0 X1", grbl::invalid_line_number},
      {"G4", grbl::value_word_missing},
      {"G53 G2 X1 I1 F100", grbl::g53_invalid_motion_mode},
      {"G80 X1", grbl::axis_words_exist},
      {"G2 Z1 I1 F100", grbl::no_axis_words_in_plane},
      {"G2 X0 Y0 R5 F100", grbl::invalid_target},
      {"G2 X10 Y1 I5 J0 F100", grbl::invalid_target},
      {"G2 X10 Y0 R4 F100", grbl::arc_radius_error},
      {"G2 X10 Y0 F100", grbl::no_offsets_in_plane},
      {"G1 X1 R5 F100", grbl::unused_words},
      {"G2 X10 Y0 I5 P2 F100", grbl::unused_words},
      {"G0 X1 L2", grbl::unused_words},
      {"T256", grbl::max_value_exceeded},
  };
  for (const Case& c : cases) EXPECT_EQ(grbl_answer(c.line), c.error) << c.line;
}

TEST(GrblCheck, LineOverflowCountsOnlySignificantCharacters) {
  // 79 characters without spaces and comments are fine, the 80th overflows (error 11).
  EXPECT_EQ(grbl_answer("G1 X1 (" + std::string(100, 'c') + ") F100"), 0);
  const std::string eighty = "G0X" + std::string(77, '1');
  EXPECT_EQ(eighty.size(), 80u);
  EXPECT_EQ(grbl_answer(eighty), grbl::line_overflow);
  const std::string seventy_nine = "G0X" + std::string(76, '1');
  EXPECT_NE(grbl_answer(seventy_nine), grbl::line_overflow);
}

TEST(GrblCheck, BlockDeleteRunsTheBlockAndM1IsIgnored) {
  ReaderOptions options;
  options.dialect = GcodeDialect::grbl;
  GcodeInterpreter in(options);
  auto moves = in.execute_line("/G0 X5", 1);
  ASSERT_TRUE(moves);
  EXPECT_EQ(moves->size(), 1u);
  auto pause = in.execute_line("M1", 2);
  ASSERT_TRUE(pause);
  EXPECT_TRUE(pause->empty());
}

TEST(GrblCheck, ProgramReportListsEveryRejectedLineAndContinues) {
  const auto result = check_grbl("$H\nG21 G90\nG1 X1\nG1 X1 F100\nG64\nT1 M6\nG0 X0\n");
  EXPECT_EQ(result.lines, 7);
  EXPECT_EQ(result.rejected, 3u);
  ASSERT_EQ(result.rejections.size(), 3u);
  EXPECT_EQ(result.rejections[0].line, 3);
  EXPECT_EQ(result.rejections[0].grbl_error, grbl::undefined_feed_rate);
  EXPECT_EQ(result.rejections[1].line, 5);
  EXPECT_EQ(result.rejections[1].grbl_error, grbl::unsupported_command);
  EXPECT_EQ(result.rejections[1].column, 1);
  EXPECT_EQ(result.rejections[2].line, 6);
  EXPECT_EQ(result.rejections[2].column, 4);
  EXPECT_EQ(result.rejections[2].grbl_text, grbl::error_message(20));
  EXPECT_EQ(result.moves, 2u);
  EXPECT_EQ(check_grbl("G64\nG64\nG64\n", 2).rejections.size(), 2u);
  EXPECT_EQ(check_grbl("G64\nG64\nG64\n", 2).rejected, 3u);
}

TEST(GrblCheck, InchFeedsAndArcsFollowGrbl) {
  ReaderOptions options;
  options.dialect = GcodeDialect::grbl;
  GcodeInterpreter in(options);
  ASSERT_TRUE(in.execute_line("G20 G1 X1 F10", 1));
  EXPECT_DOUBLE_EQ(in.state().feed_mm_per_min, 254.0);
  EXPECT_DOUBLE_EQ(in.state().position.x, 25.4);
  // Radius 100 mm, end radius 100.04 mm: GRBL allows 0.1 % of the radius, LinuxCNC only
  // 0.0283 mm absolute.
  const char* arc = "G2 X200 Y2.8287 I100 J0 F100";
  GcodeInterpreter g(options);
  EXPECT_TRUE(g.execute_line(arc, 1));
  GcodeInterpreter linuxcnc;
  EXPECT_FALSE(linuxcnc.execute_line(arc, 1));
  // 0.009 mm on a 5 mm arc is over both.
  EXPECT_EQ(grbl_answer("G2 X10 Y0.3 I5 J0 F100"), grbl::invalid_target);
}

TEST(GrblCheck, WorkOffsetsToolLengthAndProbe) {
  ReaderOptions options;
  options.dialect = GcodeDialect::grbl;
  GcodeInterpreter in(options);
  // G10 L2 P2 sets G55's offset; G55 X0 then goes to the offset.
  ASSERT_TRUE(in.execute_line("G10 L2 P2 X10 Y20 Z-5", 1));
  auto m = in.execute_line("G55 G0 X0 Y0 Z0", 2);
  ASSERT_TRUE(m);
  ASSERT_EQ(m->size(), 1u);
  EXPECT_EQ((*m)[0].end, (Point3{10, 20, -5}));
  // G10 L20 P0: the current position becomes X5 in the active system.
  ASSERT_TRUE(in.execute_line("G10 L20 P0 X5", 3));
  m = in.execute_line("G0 X5", 4);
  ASSERT_TRUE(m);
  EXPECT_TRUE(m->empty() || (*m)[0].end.x == 10.0);
  // G43.1 shifts Z targets by the offset.
  ASSERT_TRUE(in.execute_line("G54 G43.1 Z2", 5));
  m = in.execute_line("G0 Z0", 6);
  ASSERT_TRUE(m);
  EXPECT_DOUBLE_EQ((*m)[0].end.z, 2.0);
  EXPECT_EQ(grbl_answer("G43.1 X1"), grbl::g43_dynamic_axis_error);
  EXPECT_EQ(grbl_answer("G10 L2 P7 X1"), grbl::unsupported_coord_sys);
  EXPECT_EQ(grbl_answer("G10 L3 P1 X1"), grbl::unsupported_command);
  EXPECT_EQ(grbl_answer("G10 X1"), grbl::value_word_missing);
  EXPECT_EQ(grbl_answer("G10 L2 P1"), grbl::no_axis_words);
  // G38.2: a feed move to the target (contact not modelled).
  EXPECT_EQ(grbl_answer("G38.2 Z-5"), grbl::undefined_feed_rate);
  EXPECT_EQ(grbl_answer("G38.2 F100"), grbl::no_axis_words);
  EXPECT_EQ(grbl_answer("G38.2 Z0 F100"), grbl::invalid_target);
  EXPECT_EQ(grbl_answer("G38.2 Z-5 F100"), 0);
  EXPECT_EQ(grbl_answer("G38.6 Z-5 F100"), grbl::unsupported_command);
}

TEST(GrblCheck, MotionWordsWithoutAxesOnlySetTheMode) {
  GcodeInterpreter in;
  auto m = in.execute_line("G1 F100", 1);
  ASSERT_TRUE(m);
  EXPECT_TRUE(m->empty());
  EXPECT_EQ(in.state().motion, MotionMode::feed);
  m = in.execute_line("G0", 2);
  ASSERT_TRUE(m);
  EXPECT_TRUE(m->empty());
}

}  // namespace
}  // namespace basso::cam
