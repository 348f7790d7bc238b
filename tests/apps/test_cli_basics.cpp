#include <gtest/gtest.h>

#include "support/cli.hpp"

using wavetank::testing::run_cli;

TEST(Cli, HelpAndVersion) {
  auto help = run_cli("--help");
  EXPECT_EQ(help.exit_code, 0);
  for (const char* cmd : {"predict", "fit", "waves", "thickness", "twin", "campaign", "study",
                          "synth", "calibrate", "sweep"}) {
    EXPECT_NE(help.out.find(cmd), std::string::npos) << cmd;
  }
  auto version = run_cli("--version");
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_NE(version.out.find("wavetank"), std::string::npos);
  EXPECT_EQ(run_cli("predict --help").exit_code, 0);
}

TEST(Cli, UsageErrorsExitTwo) {
  EXPECT_EQ(run_cli("").exit_code, 2);
  EXPECT_EQ(run_cli("no-such-command").exit_code, 2);
  EXPECT_EQ(run_cli("predict --no-such-option 1").exit_code, 2);
  EXPECT_EQ(run_cli("predict --threads -1").exit_code, 2);
}

TEST(Cli, UnreadablePathsAreBadInputNotInternalErrors) {
  // A 300-character name: every filesystem query fails with ENAMETOOLONG.
  const std::string long_name = "/tmp/" + std::string(300, 'a');
  for (const char* cmd : {"thickness", "twin", "waves", "fit", "campaign"}) {
    auto r = run_cli(std::string(cmd) + " " + long_name);
    EXPECT_EQ(r.exit_code, 2) << cmd << "\n" << r.err;
    EXPECT_NE(r.err.find("aaaa"), std::string::npos) << cmd << "\n" << r.err;
  }
}
