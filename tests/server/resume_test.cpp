// The daemon's resume plan: cam's preamble (tests/cam/resume_preamble_test.cpp) + the program
// from the line, with the machine's dialect and safe Z.
#include "basso/server/resume.h"

#include <gtest/gtest.h>

namespace basso::server {
namespace {

const char* program =
    "(basso test)\n"   // 1
    "G21 G90\n"        // 2
    "M3 S18000\n"      // 3
    "G0 Z5\n"          // 4
    "G0 X10 Y20\n"     // 5
    "G1 Z-1.5 F300\n"  // 6
    "X30 F1200\n"      // 7
    "Y40\n"            // 8
    "G0 Z5\n"          // 9
    "M5\n";            // 10

MachineConfig machine(const char* dialect, double safe_z_mm) {
  MachineConfig m;
  m.dialect = dialect;
  m.safe_z_mm = safe_z_mm;
  return m;
}

TEST(Resume, FromLineOneIsTheProgramUnchanged) {
  auto plan = plan_resume(program, 1, machine("grbl", 5.0));
  ASSERT_TRUE(plan) << plan.error().to_string();
  EXPECT_EQ(plan->text, program);
  EXPECT_EQ(plan->preamble_lines, 0);
}

TEST(Resume, PreambleRetractsStartsTheSpindleMovesAbovePlungesThenTheRest) {
  auto plan = plan_resume(program, 8, machine("grbl", 6.0));
  ASSERT_TRUE(plan) << plan.error().to_string();
  EXPECT_EQ(
      plan->text,
      "G21 G90 G91.1 G94 G17\nG54 G0 Z6\nM3 S18000\nG4 P2\nG54 G0 X30 Y20\nG54 G1 Z-1.5 F300\nG54\n"
      "F1200\nY40\nG0 Z5\nM5\n");
  EXPECT_EQ(plan->preamble_lines, 8);
  EXPECT_EQ(plan->from_line, 8);
}

TEST(Resume, LinuxcncMachinesGetTheRs274Dialect) {
  // G40 is in the rs274 preamble only; G55 is refused by the rs274 dialect.
  auto plan = plan_resume(program, 8, machine("linuxcnc", 6.0));
  ASSERT_TRUE(plan) << plan.error().to_string();
  EXPECT_TRUE(plan->text.starts_with("G21 G90 G91.1 G94 G17 G40\n"));
  auto g55 = plan_resume("G55\nG0 X1 Y1 Z1\nG1 Z-1 F100\n", 3, machine("linuxcnc", 5.0));
  ASSERT_FALSE(g55);
  EXPECT_EQ(g55.error().code, ErrorCode::unsupported);
  EXPECT_EQ(g55.error().line, 1);
}

TEST(Resume, RefusesUnknownStartPointsAndLinesPastTheEnd) {
  auto inc = plan_resume("G91\nG1 X1 F100\nX1\n", 3, machine("grbl", 5.0));
  ASSERT_FALSE(inc);
  EXPECT_EQ(inc.error().code, ErrorCode::unsupported);
  auto past = plan_resume(program, 99, machine("grbl", 5.0));
  ASSERT_FALSE(past);
  EXPECT_EQ(past.error().code, ErrorCode::invalid_argument);
  EXPECT_FALSE(plan_resume(program, 0, machine("grbl", 5.0)));
}

}  // namespace
}  // namespace basso::server
