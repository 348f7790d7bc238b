#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "core/error.hpp"
#include "core/output.hpp"
#include "support/cli.hpp"

using wavetank::testing::read_text;
using wavetank::testing::ScratchDir;

TEST(Output, WritesAtomicallyAndReplaces) {
  ScratchDir dir;
  const std::string path = dir.file("out.json");
  wavetank::write_json_atomic(path, {{"a", 1}});
  wavetank::write_json_atomic(path, {{"a", 2}, {"nan", std::nan("")}});
  const std::string text = read_text(path);
  EXPECT_NE(text.find("\"a\": 2"), std::string::npos);
  EXPECT_NE(text.find("\"nan\": null"), std::string::npos);
  // No temporary left behind.
  int files = 0;
  for (auto& e : std::filesystem::directory_iterator(dir.path())) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
}

// number_or_nan: the number where there is one (an integer too), NaN for null (how a NaN is
// written), a missing key, a string, or a value that is not an object.
TEST(Output, NumberOrNan) {
  const nlohmann::json j = {
      {"x_m", 0.25}, {"n", 3}, {"null", nullptr}, {"s", "0.5"}, {"nested", {{"x_m", 1.0}}}};
  EXPECT_EQ(wavetank::number_or_nan(j, "x_m"), 0.25);
  EXPECT_EQ(wavetank::number_or_nan(j, "n"), 3.0);
  EXPECT_TRUE(std::isnan(wavetank::number_or_nan(j, "null")));
  EXPECT_TRUE(std::isnan(wavetank::number_or_nan(j, "missing")));
  EXPECT_TRUE(std::isnan(wavetank::number_or_nan(j, "s")));
  EXPECT_TRUE(std::isnan(wavetank::number_or_nan(j, "nested")));
  EXPECT_TRUE(std::isnan(wavetank::number_or_nan(nlohmann::json(nullptr), "x_m")));
  EXPECT_TRUE(std::isnan(wavetank::number_or_nan(nlohmann::json::array({0.25}), "x_m")));
  // What write_json_atomic writes for a NaN reads back as NaN.
  ScratchDir dir;
  const std::string path = dir.file("nan.json");
  wavetank::write_json_atomic(path, {{"h_m", std::nan("")}});
  EXPECT_TRUE(std::isnan(wavetank::number_or_nan(nlohmann::json::parse(read_text(path)), "h_m")));
}

TEST(Output, FailureLeavesExistingFileUntouched) {
  ScratchDir dir;
  EXPECT_THROW(wavetank::write_text_atomic(dir.file("missing/sub/out.txt"), "x"),
               wavetank::InputError);
  const std::string path = dir.file("keep.txt");
  wavetank::write_text_atomic(path, "original");
  std::filesystem::permissions(
      dir.path(), std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
  // Root ignores directory permissions; only assert the failure path when it applies.
  if (::geteuid() != 0) {
    EXPECT_THROW(wavetank::write_text_atomic(path, "new"), wavetank::InputError);
  }
  std::filesystem::permissions(dir.path(), std::filesystem::perms::owner_all);
  if (::geteuid() != 0) {
    EXPECT_EQ(read_text(path), "original");
  }
}

TEST(Output, ResolveBeside) {
  EXPECT_EQ(wavetank::resolve_beside("a/b/run.yaml", "x.csv"), "a/b/x.csv");
  EXPECT_EQ(wavetank::resolve_beside("a/b/run.yaml", "../../calib/t.yaml"), "calib/t.yaml");
  EXPECT_EQ(wavetank::resolve_beside("a/run.yaml", "/abs/x"), "/abs/x");
}

TEST(Output, ADeadWritersTemporaryIsRemovedByTheNextWrite) {
  wavetank::testing::ScratchDir dir;
  const std::string target = dir.file("out.json");
  // A temporary of a writer that no longer exists (pid of a reaped child) and one of a live
  // process (this one's parent: a concurrent writer) beside the target.
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  const std::string dead = target + ".tmp" + std::to_string(child) + "-1";
  const std::string live = target + ".tmp" + std::to_string(::getppid()) + "-2";
  wavetank::testing::write_text(dead, "{\"partial\":");
  wavetank::testing::write_text(live, "{\"in progress\":");
  wavetank::write_text_atomic(target, "{}\n");
  EXPECT_FALSE(std::filesystem::exists(dead));
  EXPECT_TRUE(std::filesystem::exists(live));
  EXPECT_EQ(wavetank::testing::read_text(target), "{}\n");
}
