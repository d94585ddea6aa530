// End to end: the one "--help, then parse" preamble every `basso` command shares
// (cli::ArgParser::parse_or_help) — help wherever an option may stand, not when it is another
// option's value; parse errors name the command and give exit status 2.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "e2e/cli_process.h"

namespace basso::e2e {
namespace {

void expect_help(const std::vector<std::string>& args, const std::string& usage) {
  const CliResult r = run_basso(args);
  EXPECT_EQ(r.exit_status, 0) << r.output;
  EXPECT_EQ(r.output.rfind("usage: " + usage, 0), 0u) << r.output;
  EXPECT_NE(r.output.find("  --help"), std::string::npos) << r.output;
}

TEST(CliHelp, EveryCommandAnswersHelpAndShortH) {
  const std::vector<std::pair<std::string, std::string>> commands = {
      {"version", "basso version"},     {"job", "basso job ID"},
      {"jobs", "basso jobs"},           {"start", "basso start ID"},
      {"cancel", "basso cancel ID"},    {"submit", "basso submit INPUT"},
      {"relief", "basso relief INPUT"}, {"stream", "basso stream PROGRAM"}};
  for (const auto& [command, usage] : commands) {
    SCOPED_TRACE(command);
    expect_help({command, "--help"}, usage);
    expect_help({command, "-h"}, usage);
  }
  expect_help({"sim", "grbl", "--help"}, "basso sim grbl");
  expect_help({"sim", "modbus", "-h"}, "basso sim modbus");
  expect_help({"stream", "--modbus-tcp", "127.0.0.1:1", "--help"},
              "basso stream PROGRAM --modbus-tcp");
}

TEST(CliHelp, HelpAfterOtherArgumentsStillShowsHelp) {
  expect_help({"relief", "missing.png", "--width-mm", "30", "--help"}, "basso relief INPUT");
  expect_help({"jobs", "--limit=3", "-h"}, "basso jobs");
  // Help wins over an unknown option that stands before it.
  expect_help({"version", "--bogus", "--help"}, "basso version");
}

TEST(CliHelp, HelpAsAnOptionValueIsAValueNotARequest) {
  // `--output --help` gives the prefix "--help"; the missing INPUT is then the error.
  expect_cli_failure(run_basso({"relief", "--output", "--help"}), 2,
                     "basso relief: error: usage: basso relief");
}

TEST(CliHelp, ParseErrorsNameTheCommandAndExitTwo) {
  expect_cli_failure(run_basso({"version", "--bogus"}), 2,
                     "basso version: error: unknown option --bogus");
  expect_cli_failure(run_basso({"relief", "-o"}), 2,
                     "basso relief: error: --output needs a value <OUT_PREFIX>");
  expect_cli_failure(run_basso({"job"}), 2, "basso job: error: usage: basso job ID");
  expect_cli_failure(run_basso({"sim", "grbl", "--baud=x"}), 2, "basso sim grbl: error:");
  expect_cli_failure(run_basso({"version", "--help=yes"}), 2,
                     "basso version: error: unknown option --help");
}

TEST(CliHelp, ShortAliasMeansTheLongOption) {
  // -o is --output for relief: with it the missing input file is the error, not the prefix.
  expect_cli_failure(run_basso({"relief", "missing-input.png", "-o", "/tmp/basso-never-written"}),
                     2, "missing-input.png");
}

}  // namespace
}  // namespace basso::e2e
