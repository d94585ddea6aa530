// Regression (issue 18, found by the heightmap fuzz target): a JSON number out of the range of a
// double (`1e400`) in a heightmap sidecar or a machine profile threw nlohmann's out_of_range past
// the loaders' parse_error handler, so `basso` died of an uncaught exception (and bassod would on
// a relief.json or a profile). Now it is a parse error naming the file: exit 2.
#include <gtest/gtest.h>

#include <string>

#include "core/image_files.h"
#include "e2e/cli_process.h"

namespace basso {
namespace {

using e2e::expect_cli_failure;
using e2e::run_basso;

const std::string kPortrait = BASSO_SOURCE_DIR "/examples/portrait.png";
const std::string kTools = BASSO_SOURCE_DIR "/config/tools.json";

TEST(NumberOverflowCli, RegressionSidecarNumberOutOfRangeIsAParseErrorNamingTheFile) {
  test::TempDir dir;
  auto r = run_basso({"relief", kPortrait, "-o", dir.file("relief"), "--width-mm", "20",
                      "--pitch-mm", "0.5", "--depth-mm", "2"});
  ASSERT_EQ(r.exit_status, 0) << r.output;
  std::string sidecar = test::read_file(dir.file("relief.json"));
  const auto at = sidecar.find("\"z_min_mm\"");
  ASSERT_NE(at, std::string::npos) << sidecar;
  sidecar.insert(sidecar.find_first_of(",}", at), "e400");
  test::write_file(dir.file("relief.json"), sidecar);
  r = run_basso({"toolpath", dir.file("relief.png"), "--tools", kTools, "--tool", "ball3.175",
                 "--quiet", "-o", dir.file("out.nc")});
  expect_cli_failure(r, 2, "out of the range of a double");
  EXPECT_NE(r.output.find(dir.file("relief.json")), std::string::npos) << r.output;
}

TEST(NumberOverflowCli, RegressionMachineProfileNumberOutOfRangeIsAParseErrorNamingTheFile) {
  test::TempDir dir;
  test::write_file(dir.file("p.nc"), "G21 G90\nG0 Z5\nG1 X10 F600\nM30\n");
  std::string profile = test::read_file(BASSO_SOURCE_DIR "/config/machines/hobby-router.json");
  const auto digit = profile.find_first_of("0123456789", profile.find("max_rate_mm_per_min"));
  ASSERT_NE(digit, std::string::npos);
  profile.insert(profile.find_first_not_of("0123456789.", digit), "e400");
  test::write_file(dir.file("m.json"), profile);
  const auto r =
      run_basso({"simulate", dir.file("p.nc"), "--stock-mm", "20x20x10", "--tool-kind", "ball",
                 "--tool-diameter-mm", "3", "--machine", dir.file("m.json"), "--quiet"});
  expect_cli_failure(r, 2, "out of the range of a double");
  EXPECT_NE(r.output.find(dir.file("m.json")), std::string::npos) << r.output;
}

}  // namespace
}  // namespace basso
