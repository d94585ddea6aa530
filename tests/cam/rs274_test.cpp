// Our G-code passes LinuxCNC's own interpreter: `rs274` (Debian package linuxcnc-uspace, installed
// by scripts/deps.sh) runs each program in batch mode and prints the canonical commands; it exits
// non-zero and prints the message (e.g. "Cannot do g1 with zero feed rate") on an error.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "basso/cam/job_spec.h"
#include "toolpath_checks.h"

namespace basso::cam {
namespace {

namespace fs = std::filesystem;

struct Rs274Run {
  int status = -1;
  std::string output;  // stdout and stderr
};

std::string rs274_path() {
  for (const char* dir : {"/usr/bin", "/usr/local/bin", "/bin"}) {
    const fs::path p = fs::path(dir) / "rs274";
    if (fs::exists(p)) return p.string();
  }
  return {};
}

Rs274Run rs274(const std::string& program) {
  const fs::path dir = fs::temp_directory_path() / ("basso_rs274_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path nc = dir / "program.ngc", tbl = dir / "tool.tbl", out = dir / "out.txt";
  std::ofstream(nc) << program;
  std::ofstream(tbl)
      << "T1 P1 D3.175 Z0 ;ball\nT2 P2 D3 Z0 ;ball\nT3 P3 D1 Z0 ;ball\nT4 P4 D6 Z0 ;flat\n";
  const std::string cmd = rs274_path() + " -t " + tbl.string() + " -g " + nc.string() +
                          " < /dev/null > " + out.string() + " 2>&1";
  Rs274Run r;
  r.status = std::system(cmd.c_str());
  std::ifstream in(out);
  std::stringstream ss;
  ss << in.rdbuf();
  r.output = ss.str();
  fs::remove_all(dir);
  return r;
}

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

Toolpath three_operation_job(GcodeDialect dialect) {
  auto lib = load_tool_library(std::string(BASSO_SOURCE_DIR) + "/config/tools.json");
  EXPECT_TRUE(lib);
  const std::string spec = std::string(R"({"dialect": ")") + std::string(to_string(dialect)) + R"(",
    "comments": true,
    "operations": [
      {"strategy": "rough", "tool": "flat3.175", "stepdown_mm": 1.0, "entry": "ramp"},
      {"strategy": "raster-xy", "tool": "ball3", "stepover_mm": 0.6},
      {"strategy": "waterline", "tool": "ball3", "stepdown_mm": 0.8}]})";
  auto job = parse_job_spec(spec, *lib);
  EXPECT_TRUE(job) << job.error().to_string();
  auto tp = plan_job(test::random_relief(50, 60, 0.2, 8, 2.5), *job);
  EXPECT_TRUE(tp) << tp.error().to_string();
  return *tp;
}

TEST(Rs274, InterpreterIsInstalled) {
  ASSERT_FALSE(rs274_path().empty())
      << "LinuxCNC's rs274 interpreter is missing: run scripts/deps.sh (installs linuxcnc-uspace "
         "with --no-install-recommends)";
}

TEST(Rs274, DetectsABrokenProgram) {
  ASSERT_FALSE(rs274_path().empty()) << "rs274 missing: run scripts/deps.sh";
  const Rs274Run r = rs274("G21 G90\nG1 X1\nM2\n");  // a feed move without a feed rate
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("zero feed rate"), std::string::npos) << r.output;
}

TEST(Rs274, AcceptsEveryDialectsProgram) {
  ASSERT_FALSE(rs274_path().empty()) << "rs274 missing: run scripts/deps.sh";
  for (GcodeDialect d : {GcodeDialect::linuxcnc, GcodeDialect::grbl}) {
    SCOPED_TRACE(std::string(to_string(d)));
    const Toolpath tp = three_operation_job(d);
    auto text = write_gcode(tp, {.dialect = d, .comments = true});
    ASSERT_TRUE(text) << text.error().to_string();
    const Rs274Run r = rs274(*text);
    EXPECT_EQ(r.status, 0) << r.output.substr(r.output.size() > 2000 ? r.output.size() - 2000 : 0);
    EXPECT_EQ(r.output.find("Cannot"), std::string::npos);
    EXPECT_NE(r.output.find("PROGRAM_END"), std::string::npos);
    // The interpreter saw every cutting move: one STRAIGHT_FEED per G1 line that moves.
    std::size_t feeds = 0;
    for (const auto& op : tp.operations)
      for (std::size_t i = 0; i < op.moves.size(); ++i) feeds += op.moves[i].kind == MoveKind::feed;
    EXPECT_EQ(static_cast<std::size_t>(count(r.output, "STRAIGHT_FEED(")), feeds);
    if (d == GcodeDialect::linuxcnc) {
      EXPECT_EQ(count(r.output, "CHANGE_TOOL("), 2);  // flat, then ball3 (shared by two operations)
      EXPECT_NE(r.output.find("SET_MOTION_CONTROL_MODE(CANON_CONTINUOUS, 0.010000)"),
                std::string::npos);
    }
  }
}

}  // namespace
}  // namespace basso::cam
