// The executable links no OpenCV; the video commands load wavetank_video_plugin.so on first
// need (apps/video_plugin.hpp, docs/video.md). Checked from the outside: the ELF NEEDED
// entries and the loader's view (ldd), and the commands on both sides of the split.

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "support/cli.hpp"

using wavetank::testing::run_cli;
using wavetank::testing::source_path;

namespace {

// stdout of a shell command (empty when it cannot run).
std::string command_output(const std::string& command) {
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(::popen(command.c_str(), "r"), &::pclose);
  std::string out;
  if (!pipe) return out;
  char buffer[4096];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe.get())) > 0) out.append(buffer, n);
  return out;
}

std::string plugin_path() {
  return (std::filesystem::path(WAVETANK_EXE).parent_path() / "wavetank_video_plugin.so").string();
}

// Sets an environment variable for the commands run in this scope.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    ::setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() { ::unsetenv(name_); }

 private:
  const char* name_;
};

}  // namespace

TEST(VideoPlugin, ExecutableNeedsNoOpenCvLibrary) {
  const std::string needed = command_output("readelf -d '" + std::string(WAVETANK_EXE) + "'");
  ASSERT_NE(needed.find("(NEEDED)"), std::string::npos) << "readelf failed:\n" << needed;
  EXPECT_NE(needed.find("libstdc++"), std::string::npos) << needed;
  EXPECT_EQ(needed.find("opencv"), std::string::npos) << needed;
  // ... nor does anything it needs (what the loader maps at start-up).
  const std::string loaded = command_output("ldd '" + std::string(WAVETANK_EXE) + "'");
  ASSERT_NE(loaded.find("libc.so"), std::string::npos) << "ldd failed:\n" << loaded;
  EXPECT_EQ(loaded.find("opencv"), std::string::npos) << loaded;
}

TEST(VideoPlugin, PluginBesideTheExecutableCarriesOpenCv) {
  ASSERT_TRUE(std::filesystem::exists(plugin_path())) << plugin_path();
  const std::string needed = command_output("readelf -d '" + plugin_path() + "'");
  EXPECT_NE(needed.find("libopencv_videoio"), std::string::npos) << needed;
  // One exported entry (the table), not the symbols of its static libraries.
  const std::string symbols = command_output("readelf --dyn-syms -W '" + plugin_path() + "'");
  EXPECT_NE(symbols.find("wavetank_video_plugin_entry"), std::string::npos) << symbols;
  EXPECT_EQ(symbols.find("measure_run"), std::string::npos);
}

TEST(VideoPlugin, WavesAndThicknessRunOnBothSidesOfTheSplit) {
  const std::string run = source_path("sample_data/runs/run1");
  wavetank::testing::ScratchDir dir;
  const auto waves = run_cli("waves '" + run + "' -q --json '" + dir.file("w.json") + "'");
  ASSERT_EQ(waves.exit_code, 0) << waves.err;
  EXPECT_NE(wavetank::testing::read_text(dir.file("w.json")).find("\"frequency_hz\""),
            std::string::npos);
  const auto thickness =
      run_cli("thickness '" + run + "' --stride 8 -q --json '" + dir.file("t.json") + "'");
  ASSERT_EQ(thickness.exit_code, 0) << thickness.err;
  EXPECT_NE(wavetank::testing::read_text(dir.file("t.json")).find("\"equilibrium_thickness_m\""),
            std::string::npos);
}

TEST(VideoPlugin, MissingPluginIsBadInputNamingThePathAndOnlyForVideo) {
  const std::string missing = "/nonexistent/wavetank-test/wavetank_video_plugin.so";
  const ScopedEnv env("WAVETANK_VIDEO_PLUGIN", missing);
  const std::string run = source_path("sample_data/runs/run1");
  wavetank::testing::ScratchDir dir;
  // Commands without video never load it.
  EXPECT_EQ(run_cli("--version").exit_code, 0);
  const auto waves = run_cli("waves '" + run + "' -q --json '" + dir.file("w.json") + "'");
  EXPECT_EQ(waves.exit_code, 0) << waves.err;
  for (const std::string& args :
       {"thickness '" + run + "' -q", "synth video --out '" + dir.file("v") + "' -q",
        "calibrate window --camera '" + run + "/side_camera.yaml' --points x.csv -q"}) {
    const auto r = run_cli(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(missing), std::string::npos) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("video plugin"), std::string::npos) << args << "\n" << r.err;
  }
}
