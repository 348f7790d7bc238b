// Output faults, end to end (issue 8): the --json target's directory is missing, is a file,
// is read-only or is full, or the target is a directory. Each -> exit 2 with the path in the
// message, the previous output byte for byte untouched and no partial or temporary file.
// "Full" and "read-only" use a 64 KiB tmpfs mounted on a directory this test creates, only
// when `mount` works (root in a container that allows it); otherwise they are skipped.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "battery.hpp"
#include "support/cli.hpp"

using wavetank::testing::good_fit_table;
using wavetank::testing::kPreviousOutput;
using wavetank::testing::read_text;
using wavetank::testing::run_cli;
using wavetank::testing::ScratchDir;
using wavetank::testing::stray_files;
using wavetank::testing::write_text;

namespace {

constexpr int kExitBadInput = 2;

// A tmpfs small enough to fill in a moment; the fit JSON (~1 KiB) cannot fit once it is full.
constexpr const char* kTmpfsOptions = "size=64k";

// A tmpfs on `dir` for the test's lifetime; mounted() is false when mounting is not allowed.
class SmallTmpfs {
 public:
  explicit SmallTmpfs(const std::filesystem::path& dir) : dir_(dir) {
    std::filesystem::create_directories(dir_);
    mounted_ = ::mount("tmpfs", dir_.c_str(), "tmpfs", 0, kTmpfsOptions) == 0;
  }
  ~SmallTmpfs() {
    if (mounted_) ::umount2(dir_.c_str(), MNT_DETACH);
  }
  SmallTmpfs(const SmallTmpfs&) = delete;
  SmallTmpfs& operator=(const SmallTmpfs&) = delete;
  bool mounted() const { return mounted_; }
  bool remount_read_only() {
    return ::mount("tmpfs", dir_.c_str(), "tmpfs", MS_REMOUNT | MS_RDONLY, kTmpfsOptions) == 0;
  }
  /// Writes a filler file until the file system refuses more (ENOSPC).
  void fill() const {
    std::FILE* f = std::fopen((dir_ / "filler").c_str(), "wb");
    ASSERT_NE(f, nullptr);
    const std::string block(4096, 'f');
    while (std::fwrite(block.data(), 1, block.size(), f) == block.size() && std::fflush(f) == 0) {
    }
    std::fclose(f);
  }

 private:
  std::filesystem::path dir_;
  bool mounted_ = false;
};

// Runs `fit` on a good table with --json `out`; expects exit 2 naming `out`.
wavetank::testing::CliResult fit_into(const ScratchDir& input, const std::string& out) {
  write_text(input.file("t.csv"), good_fit_table());
  return run_cli("fit '" + input.file("t.csv") + "' -q --json '" + out + "'");
}

}  // namespace

TEST(OutputFaults, MissingOutputDirectory) {
  ScratchDir dir;
  const std::string out = dir.file("no/such/dir/fit.json");
  const auto r = fit_into(dir, out);
  EXPECT_EQ(r.exit_code, kExitBadInput) << r.err;
  EXPECT_NE(r.err.find(out), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("no")));
}

TEST(OutputFaults, OutputDirectoryIsAFile) {
  ScratchDir dir;
  write_text(dir.file("plain"), "a file, not a directory");
  const std::string out = dir.file("plain/fit.json");
  const auto r = fit_into(dir, out);
  EXPECT_EQ(r.exit_code, kExitBadInput) << r.err;
  EXPECT_NE(r.err.find(out), std::string::npos) << r.err;
  EXPECT_EQ(read_text(dir.file("plain")), "a file, not a directory");
}

TEST(OutputFaults, OutputIsADirectory) {
  ScratchDir dir;
  std::filesystem::create_directories(dir.file("out/fit.json"));
  write_text(dir.file("out/fit.json/keep"), kPreviousOutput);
  const std::string out = dir.file("out/fit.json");
  const auto r = fit_into(dir, out);
  EXPECT_EQ(r.exit_code, kExitBadInput) << r.err;
  EXPECT_NE(r.err.find(out), std::string::npos) << r.err;
  EXPECT_EQ(read_text(dir.file("out/fit.json/keep")), kPreviousOutput);
  EXPECT_EQ(stray_files(dir.file("out"), "fit.json"), "");  // the temporary was removed
}

TEST(OutputFaults, ReadOnlyDirectoryByPermissions) {
  if (::geteuid() == 0) GTEST_SKIP() << "root ignores permission bits (see the tmpfs case)";
  ScratchDir dir;
  std::filesystem::create_directories(dir.file("ro"));
  const std::string out = dir.file("ro/fit.json");
  write_text(out, kPreviousOutput);
  std::filesystem::permissions(
      dir.file("ro"), std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
  const auto r = fit_into(dir, out);
  std::filesystem::permissions(dir.file("ro"), std::filesystem::perms::owner_all);
  EXPECT_EQ(r.exit_code, kExitBadInput) << r.err;
  EXPECT_NE(r.err.find(out), std::string::npos) << r.err;
  EXPECT_EQ(read_text(out), kPreviousOutput);
  EXPECT_EQ(stray_files(dir.file("ro"), "fit.json"), "");
}

TEST(OutputFaults, ReadOnlyFileSystem) {
  ScratchDir dir;
  SmallTmpfs fs(dir.path() / "mnt");
  if (!fs.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here: " << std::strerror(errno);
  const std::string out = dir.file("mnt/fit.json");
  write_text(out, kPreviousOutput);
  ASSERT_TRUE(fs.remount_read_only()) << std::strerror(errno);
  const auto r = fit_into(dir, out);
  EXPECT_EQ(r.exit_code, kExitBadInput) << r.err;
  EXPECT_NE(r.err.find(out), std::string::npos) << r.err;
  EXPECT_EQ(read_text(out), kPreviousOutput);
  EXPECT_EQ(stray_files(dir.file("mnt"), "fit.json"), "");
}

TEST(OutputFaults, DiskFull) {
  ScratchDir dir;
  SmallTmpfs fs(dir.path() / "mnt");
  if (!fs.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here: " << std::strerror(errno);
  const std::string out = dir.file("mnt/fit.json");
  write_text(out, kPreviousOutput);
  fs.fill();
  const auto r = fit_into(dir, out);
  EXPECT_EQ(r.exit_code, kExitBadInput) << r.err;
  EXPECT_NE(r.err.find(out), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("No space left"), std::string::npos) << r.err;
  EXPECT_EQ(read_text(out), kPreviousOutput);
  EXPECT_EQ(stray_files(dir.file("mnt"), "fit.json"), "filler ");
}

TEST(OutputFaults, OverlongOutputPath) {
  // Found by this battery: exit 1 (filesystem_error escapes write_text_atomic).
  ScratchDir dir;
  const std::string out = dir.file(std::string(300, 'a') + "/fit.json");
  const auto r = fit_into(dir, out);
  WAVETANK_PENDING_FIX(r.exit_code == 1, "src/core/output.cpp:19 (is_directory(dir, ec))");
  EXPECT_EQ(r.exit_code, kExitBadInput) << r.err;
  EXPECT_NE(r.err.find(out), std::string::npos) << r.err;
}

TEST(OutputFaults, SuccessfulRunReplacesThePreviousOutputWhole) {
  // The counterpart: a good run replaces the old file atomically, leaving no temporary.
  ScratchDir dir;
  const std::string out = dir.file("fit.json");
  write_text(out, kPreviousOutput);
  write_text(dir.file("t.csv"), good_fit_table());
  const auto r = run_cli("fit '" + dir.file("t.csv") + "' -q --json '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(read_text(out), kPreviousOutput);
  EXPECT_EQ(stray_files(dir.path(), "fit.json"), "t.csv ");
}

// A full device as the target (the node of /dev/full, made in the scratch dir so that a
// writer renaming over it could only ever replace this copy). Before the fix the atomic
// writer wrote a temporary beside it and renamed it over the node: exit 0, the device gone,
// and `--json /dev/stdout` as root replaced the system's /dev/stdout.
TEST(OutputFaults, FullDeviceAsTarget) {
  ScratchDir dir;
  const std::string out = dir.file("full");
  if (::mknod(out.c_str(), S_IFCHR | 0666, ::makedev(1, 7)) != 0) {
    GTEST_SKIP() << "cannot make a device node here: " << std::strerror(errno);
  }
  const auto r = fit_into(dir, out);
  EXPECT_EQ(r.exit_code, kExitBadInput) << r.err;
  EXPECT_NE(r.err.find(out), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("No space left"), std::string::npos) << r.err;
  EXPECT_TRUE(std::filesystem::is_character_file(out)) << "the device node was replaced";
  EXPECT_EQ(stray_files(dir.path(), "full"), "t.csv ");
}

// A named pipe as the target: the JSON goes into the pipe (read by `cat` here), the pipe
// stays a pipe, nothing is left beside it.
TEST(OutputFaults, NamedPipeAsTarget) {
  ScratchDir dir;
  const std::string out = dir.file("pipe");
  ASSERT_EQ(::mkfifo(out.c_str(), 0644), 0) << std::strerror(errno);
  write_text(dir.file("t.csv"), good_fit_table());
  const std::string reader =
      "cat '" + out + "' > '" + dir.file("got.json") + "' 2>/dev/null </dev/null &";
  ASSERT_EQ(std::system(reader.c_str()), 0);
  const auto r = run_cli("fit '" + dir.file("t.csv") + "' -q --json '" + out + "'");
  // If nothing opened the pipe for writing (the old writer renamed over it), the background
  // cat would wait forever: open and close the write end once to let it finish.
  if (std::filesystem::is_fifo(out)) {
    const int fd = ::open(out.c_str(), O_WRONLY | O_NONBLOCK);
    if (fd >= 0) ::close(fd);
  }
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (int i = 0; i < 500 && read_text(dir.file("got.json")).find("slope") == std::string::npos;
       ++i) {
    ::usleep(10000);  // the background cat writes got.json as the pipe closes
  }
  EXPECT_NE(read_text(dir.file("got.json")).find("\"slope\""), std::string::npos);
  EXPECT_TRUE(std::filesystem::is_fifo(out));
  EXPECT_TRUE(stray_files(dir.path(), "pipe") == "got.json t.csv " ||
              stray_files(dir.path(), "pipe") == "t.csv got.json ")
      << stray_files(dir.path(), "pipe");
}

// Unwritable --out of the commands that write a directory of results (sweep, synth video):
// a read-only file system -> exit 2 naming the directory, nothing written.
TEST(OutputFaults, ReadOnlyOutDirectoryOfSweepAndSynth) {
  ScratchDir dir;
  SmallTmpfs fs(dir.path() / "mnt");
  if (!fs.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here: " << std::strerror(errno);
  ASSERT_TRUE(fs.remount_read_only()) << std::strerror(errno);
  write_text(dir.file("a.scene.yaml"),
             "name: a\nwave: {amplitude_m: 0.01, frequency_hz: 1.0}\n"
             "domain: {x_min_m: 0.0, barrier_x_m: 1.0, width_m: 0.3, sides: periodic, "
             "water_depth_m: 0.5}\nfloes: {shape: square, size_m: 0.05, thickness_m: 0.006}\n"
             "run: {duration_s: 0.1}\n");
  write_text(dir.file("cases.yaml"), "cases:\n  - {scene: a.scene.yaml}\n");
  const auto results = wavetank::testing::run_cli_all(
      {"sweep '" + dir.file("cases.yaml") + "' -q --out '" + dir.file("mnt/sweep") + "'",
       "synth video -q --width-px 64 --height-px 64 --duration-s 0.3 --out '" +
           dir.file("mnt/video") + "'",
       "twin '" + dir.file("a.scene.yaml") + "' -q --json '" + dir.file("mnt/twin.json") + "'",
       "twin '" + dir.file("a.scene.yaml") + "' -q --checkpoint '" + dir.file("mnt/c.ckpt") +
           "' --every 0.05"});
  const char* names[] = {"mnt/sweep", "mnt/video", "mnt/twin.json", "mnt/c.ckpt"};
  for (std::size_t i = 0; i < results.size(); ++i) {
    EXPECT_EQ(results[i].exit_code, kExitBadInput) << names[i] << ": " << results[i].err;
    EXPECT_NE(results[i].err.find(dir.file(names[i])), std::string::npos)
        << names[i] << ": " << results[i].err;
  }
  EXPECT_EQ(stray_files(dir.file("mnt"), ""), "");
}
