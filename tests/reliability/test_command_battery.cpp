// Bad-input battery of every command that reads files (issue 8): twin, waves, thickness,
// sweep, calibrate transducers/window, synth waves/video. Each case is one defect away from a
// valid input (missing, empty, truncated, binary garbage, NaN/Inf, unknown key, wrong unit,
// nonphysical value) and must end in exit 2 (3 where a command reports failed work), a
// message naming the file (and the field where one is at fault), the previous --json output
// byte for byte unchanged, and no temporary file beside it. Cases run concurrently.

#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "battery.hpp"
#include "support/cli.hpp"

namespace {

using wavetank::testing::kPreviousOutput;
using wavetank::testing::read_text;
using wavetank::testing::ScratchDir;
using wavetank::testing::source_path;
using wavetank::testing::stray_files;
using wavetank::testing::write_text;
namespace fs = std::filesystem;

struct Case {
  std::string name;
  std::string args;                 // command line without --json
  std::vector<std::string> expect;  // substrings of stderr (the file, the field)
  int exit_code = 2;
};

std::string random_bytes(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::string s(n, '\0');
  for (auto& ch : s) ch = static_cast<char>(rng() & 0xff);
  return s;
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

// Runs every case with --json into its own directory holding a previous output, then checks
// the contract.
void expect_refused(const std::vector<Case>& cases, const ScratchDir& dir) {
  std::vector<std::string> args;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const fs::path out = dir.path() / ("out" + std::to_string(i));
    fs::create_directories(out);
    write_text((out / "r.json").string(), kPreviousOutput);
    args.push_back(cases[i].args + " -q --threads 1 --json '" + (out / "r.json").string() + "'");
  }
  const auto results = wavetank::testing::run_cli_all(args);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto& c = cases[i];
    const auto& r = results[i];
    EXPECT_EQ(r.exit_code, c.exit_code) << c.name << ": " << r.err;
    for (const auto& s : c.expect) {
      EXPECT_NE(r.err.find(s), std::string::npos)
          << c.name << " must name '" << s << "': " << r.err;
    }
    const fs::path out = dir.path() / ("out" + std::to_string(i));
    EXPECT_EQ(read_text((out / "r.json").string()), kPreviousOutput) << c.name;
    EXPECT_EQ(stray_files(out, "r.json"), "") << c.name;
  }
}

// A copy of sample run 1 (run.yaml with an absolute calibration path) in `dir/name`.
std::string copy_run(const ScratchDir& dir, const std::string& name) {
  const fs::path to = dir.path() / name;
  fs::copy(source_path("sample_data/runs/run1"), to, fs::copy_options::recursive);
  const std::string yaml = (to / "run.yaml").string();
  write_text(yaml, replace(read_text(yaml), "../../../calib/transducers.yaml",
                           source_path("calib/transducers.yaml")));
  return to.string();
}

const char* const kScene =
    "name: tiny\n"
    "wave: {amplitude_m: 0.01, frequency_hz: 1.0}\n"
    "domain: {x_min_m: 0.0, barrier_x_m: 1.0, width_m: 0.3, sides: periodic, water_depth_m: "
    "0.5}\n"
    "floes: {shape: square, size_m: 0.05, thickness_m: 0.006, density_kg_m3: 900}\n"
    "supply: {initial: {concentration: 0.5, x_from_m: 0.5, x_to_m: 1.0}}\n"
    "run: {duration_s: 0.2}\n";

}  // namespace

TEST(CommandBattery, TwinSceneFiles) {
  ScratchDir dir;
  const std::string good = kScene;
  struct Edit {
    std::string name, text, field;
  };
  const std::vector<Edit> edits = {
      {"empty", "", ""},
      {"comment only", "# nothing\n", ""},
      {"truncated", good.substr(0, good.size() * 6 / 10), ""},
      {"binary garbage", random_bytes(4096, 8), ""},
      {"NaN amplitude", replace(good, "amplitude_m: 0.01", "amplitude_m: .nan"),
       "wave.amplitude_m"},
      {"Inf frequency", replace(good, "frequency_hz: 1.0", "frequency_hz: .inf"),
       "wave.frequency_hz"},
      {"1e999 depth", replace(good, "water_depth_m: 0.5", "water_depth_m: 1e999"),
       "domain.water_depth_m"},
      {"unknown key", replace(good, "frequency_hz: 1.0}", "frequency_hz: 1.0, period_s: 1}"),
       "period_s"},
      {"wrong unit (size_cm: the missing size_m is named)",
       replace(good, "size_m: 0.05", "size_cm: 5"), "floes.size_m"},
      {"denser than water", replace(good, "density_kg_m3: 900", "density_kg_m3: 1100"),
       "density_kg_m3"},
      {"negative size", replace(good, "size_m: 0.05", "size_m: -0.05"), "floes.size_m"},
      {"zero duration", replace(good, "duration_s: 0.2", "duration_s: 0"), "run.duration_s"},
      {"text for a number", replace(good, "thickness_m: 0.006", "thickness_m: thin"),
       "floes.thickness_m"},
      {"barrier before x_min", replace(good, "barrier_x_m: 1.0", "barrier_x_m: -1.0"),
       "barrier_x_m"},
  };
  std::vector<Case> cases;
  for (std::size_t i = 0; i < edits.size(); ++i) {
    const std::string path = dir.file("s" + std::to_string(i) + ".scene.yaml");
    write_text(path, edits[i].text);
    Case c{edits[i].name, "twin '" + path + "'", {path}};
    if (!edits[i].field.empty()) c.expect.push_back(edits[i].field);
    cases.push_back(c);
  }
  cases.push_back(
      {"missing", "twin '" + dir.file("none.scene.yaml") + "'", {dir.file("none.scene.yaml")}});
  write_text(dir.file("good.scene.yaml"), good);
  cases.push_back({"negative --duration-s",
                   "twin '" + dir.file("good.scene.yaml") + "' --duration-s -1",
                   {"--duration-s"}});
  cases.push_back(
      {"--checkpoint without --every",
       "twin '" + dir.file("good.scene.yaml") + "' --checkpoint '" + dir.file("c.ckpt") + "'",
       {"--every"}});
  expect_refused(cases, dir);
}

TEST(CommandBattery, WavesRunDirectories) {
  ScratchDir dir;
  std::vector<Case> cases;
  auto add = [&](const std::string& name, auto&& edit, std::vector<std::string> expect) {
    const std::string run = copy_run(dir, "w" + std::to_string(cases.size()));
    edit(run);
    for (auto& e : expect) {
      if (e.rfind("RUN", 0) == 0) e = run + e.substr(3);
    }
    cases.push_back({name, "waves '" + run + "'", expect});
  };
  const std::string yaml_good = read_text(source_path("sample_data/runs/run1/run.yaml"));
  const std::string csv_good = read_text(source_path("sample_data/runs/run1/transducers.csv"));
  add("run.yaml empty", [](const std::string& r) { write_text(r + "/run.yaml", ""); },
      {"RUN/run.yaml"});
  add("run.yaml garbage",
      [](const std::string& r) { write_text(r + "/run.yaml", random_bytes(4096, 1)); },
      {"RUN/run.yaml"});
  add("unknown transducers key",
      [](const std::string& r) {
        write_text(r + "/run.yaml", replace(read_text(r + "/run.yaml"), "  units: volt",
                                            "  units: volt\n  gain: 2"));
      },
      {"RUN/run.yaml", "transducers.gain"});
  add("negative depth",
      [](const std::string& r) {
        write_text(r + "/run.yaml", replace(read_text(r + "/run.yaml"), "water_depth_m: 0.56",
                                            "water_depth_m: -0.56"));
      },
      {"RUN/run.yaml", "water_depth_m"});
  add("depth in cm",
      [](const std::string& r) {
        write_text(r + "/run.yaml", replace(read_text(r + "/run.yaml"), "water_depth_m: 0.56",
                                            "water_depth_cm: 56"));
      },
      {"RUN/run.yaml", "water_depth_m"});  // the required key is named first
  add("record empty", [](const std::string& r) { write_text(r + "/transducers.csv", ""); },
      {"RUN/transducers.csv"});
  add("record header only",
      [&](const std::string& r) {
        write_text(r + "/transducers.csv", csv_good.substr(0, csv_good.find('\n', 80) + 1));
      },
      {"RUN/transducers.csv"});
  add("record truncated mid-row",
      [&](const std::string& r) {
        const auto cut = csv_good.find('\n', csv_good.size() / 2) + 20;
        write_text(r + "/transducers.csv", csv_good.substr(0, cut));
      },
      {"RUN/transducers.csv", "line"});
  add("record binary garbage",
      [](const std::string& r) { write_text(r + "/transducers.csv", random_bytes(65536, 2)); },
      {"RUN/transducers.csv"});
  add("Inf cell",
      [&](const std::string& r) {
        write_text(r + "/transducers.csv", replace(csv_good, ",1.25366211,", ",inf,"));
      },
      {"RUN/transducers.csv", "line"});
  add("time not increasing",
      [&](const std::string& r) {
        std::string s = csv_good;
        const auto third = s.find('\n', s.find('\n', s.find('\n') + 1) + 1) + 1;  // 3rd line
        s.insert(third, "0,1,1,1,1,1,1,1,1\n");
        write_text(r + "/transducers.csv", s);
      },
      {"RUN/transducers.csv", "time_s"});
  add("calibration garbage",
      [](const std::string& r) {
        write_text(r + "/calib.yaml", random_bytes(2048, 3));
        write_text(r + "/run.yaml", replace(read_text(r + "/run.yaml"),
                                            "calibration: " + source_path("calib/transducers.yaml"),
                                            "calibration: calib.yaml"));
      },
      {"RUN/calib.yaml"});
  add("calibration missing",
      [](const std::string& r) {
        write_text(r + "/run.yaml", replace(read_text(r + "/run.yaml"),
                                            "calibration: " + source_path("calib/transducers.yaml"),
                                            "calibration: nowhere.yaml"));
      },
      {"nowhere.yaml"});
  cases.push_back({"missing run dir", "waves '" + dir.file("none") + "'", {dir.file("none")}});
  (void)yaml_good;
  expect_refused(cases, dir);
}

TEST(CommandBattery, ThicknessVideoAndCamera) {
  ScratchDir dir;
  std::vector<Case> cases;
  const std::string video = read_text(source_path("sample_data/runs/run1/side_window.avi"));
  const std::string camera = read_text(source_path("sample_data/runs/run1/side_camera.yaml"));
  auto add = [&](const std::string& name, const std::string& file, const std::string& content,
                 std::vector<std::string> expect) {
    const std::string run = copy_run(dir, "t" + std::to_string(cases.size()));
    write_text(run + "/" + file, content);
    for (auto& e : expect) {
      if (e.rfind("RUN", 0) == 0) e = run + e.substr(3);
    }
    cases.push_back({name, "thickness '" + run + "'", expect});
  };
  add("video empty", "side_window.avi", "", {"RUN/side_window.avi"});
  add("video garbage", "side_window.avi", random_bytes(65536, 4), {"RUN/side_window.avi"});
  add("video header only", "side_window.avi", video.substr(0, 3000), {"RUN/side_window.avi"});
  add("video text", "side_window.avi", "not a video\n", {"RUN/side_window.avi"});
  add("camera empty", "side_camera.yaml", "", {"RUN/side_camera.yaml"});
  add("camera garbage", "side_camera.yaml", random_bytes(4096, 5), {"RUN/side_camera.yaml"});
  add("camera top level a list", "side_camera.yaml", "%YAML:1.0\n- {image_width: 960}\n",
      {"RUN/side_camera.yaml"});
  add("camera truncated", "side_camera.yaml", camera.substr(0, camera.size() / 2),
      {"RUN/side_camera.yaml"});
  add("camera NaN homography", "side_camera.yaml",
      replace(camera, "1.3888888888888889e-03, 0., 1.41", ".nan, 0., 1.41"),
      {"RUN/side_camera.yaml", "window_homography"});
  add("camera singular homography", "side_camera.yaml",
      replace(camera, "-1.3888888888888889e-03", "0."),
      {"RUN/side_camera.yaml", "window_homography"});
  add("camera zero width", "side_camera.yaml",
      replace(camera, "image_width: 720", "image_width: 0"),
      {"RUN/side_camera.yaml", "image_width"});
  {
    const std::string run = copy_run(dir, "t_missing_camera");
    fs::remove(run + "/side_camera.yaml");
    cases.push_back({"camera missing", "thickness '" + run + "'", {run + "/side_camera.yaml"}});
  }
  expect_refused(cases, dir);
}

TEST(CommandBattery, SweepCasesFiles) {
  ScratchDir dir;
  write_text(dir.file("a.scene.yaml"), kScene);
  write_text(dir.file("bad.scene.yaml"),
             replace(kScene, "density_kg_m3: 900", "density_kg_m3: 1100"));
  struct Edit {
    std::string name, text;
    std::vector<std::string> expect;
    int exit_code = 2;
  };
  const std::vector<Edit> edits = {
      {"empty", "", {}},
      {"garbage", random_bytes(4096, 6), {}},
      {"cases not a list", "cases: 5\n", {"cases"}},
      {"no cases", "cases: []\n", {"cases"}},
      {"unknown key", "cases:\n  - {scene: a.scene.yaml, colour: red}\n", {"colour"}},
      {"missing scene", "cases:\n  - {scene: none.scene.yaml}\n", {"cases[0].scene"}},
      {"bad name", "cases:\n  - {scene: a.scene.yaml, name: \"../x\"}\n", {"name"}},
      {"duplicate name",
       "cases:\n  - {scene: a.scene.yaml}\n  - {scene: a.scene.yaml}\n",
       {"duplicate"}},
      // A bad scene inside is a failed case: recorded, retried on the next start, exit 3.
      {"nonphysical scene",
       "cases:\n  - {scene: bad.scene.yaml}\n",
       {"bad.scene.yaml", "density_kg_m3"},
       3},
  };
  std::vector<Case> cases;
  for (std::size_t i = 0; i < edits.size(); ++i) {
    const std::string path = dir.file("cases" + std::to_string(i) + ".yaml");
    write_text(path, edits[i].text);
    Case c{edits[i].name,
           "sweep -v '" + path + "' --out '" + dir.file("sweep" + std::to_string(i)) + "'",
           edits[i].expect, edits[i].exit_code};
    if (c.exit_code == 2) c.expect.push_back(path);
    cases.push_back(c);
  }
  // The failed case's message is in the summary JSON, not necessarily on stderr: accept it
  // there (the JSON is written for exit 3, so the "unchanged" check does not apply).
  std::vector<Case> refused(cases.begin(), cases.end() - 1);
  expect_refused(refused, dir);
  const Case& failed = cases.back();
  const auto r =
      wavetank::testing::run_cli(failed.args + " -q --json '" + dir.file("f.json") + "'");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  const std::string summary = read_text(dir.file("f.json"));
  for (const auto& s : failed.expect) {
    EXPECT_NE((summary + r.err).find(s), std::string::npos) << s << ": " << summary << r.err;
  }
  EXPECT_FALSE(fs::exists(dir.file("sweep8/results.csv")));
}

TEST(CommandBattery, CalibrateAndSynthOptions) {
  ScratchDir dir;
  write_text(dir.file("static.csv"), "time_s,ch1\n0,1.0\n1,1.0\n2,1.5\n3,1.5\n");
  write_text(dir.file("garbage.csv"), random_bytes(4096, 7));
  write_text(dir.file("nan.csv"), "time_s,ch1\n0,1.0\n1,nan\n2,1.5\n3,1.5\n");
  write_text(dir.file("camera.yaml"), random_bytes(2048, 9));
  write_text(dir.file("points.csv"), "u_px,v_px,x_m,z_m\n1,2,inf,0\n");
  const std::string cam = source_path("calib/side_camera.yaml");
  const std::vector<Case> cases = {
      {"static record missing",
       "calibrate transducers '" + dir.file("none.csv") + "' --levels 0:1=0.1,2:3=0.2",
       {dir.file("none.csv")}},
      {"static record garbage",
       "calibrate transducers '" + dir.file("garbage.csv") + "' --levels 0:1=0.1,2:3=0.2",
       {dir.file("garbage.csv")}},
      {"static record NaN",
       "calibrate transducers '" + dir.file("nan.csv") + "' --levels 0:1=0.1,2:3=0.2",
       {dir.file("nan.csv")}},
      {"levels nonsense",
       "calibrate transducers '" + dir.file("static.csv") + "' --levels banana",
       {"--levels"}},
      {"levels negative head",
       "calibrate transducers '" + dir.file("static.csv") + "' --levels 0:1=-0.1,2:3=nan",
       {"--levels"}},
      {"window: camera garbage",
       "calibrate window --camera '" + dir.file("camera.yaml") + "' --points '" +
           dir.file("points.csv") + "' --out '" + dir.file("c.yaml") + "'",
       {dir.file("camera.yaml")}},
      {"window: Inf point",
       "calibrate window --camera '" + cam + "' --points '" + dir.file("points.csv") + "' --out '" +
           dir.file("c.yaml") + "'",
       {dir.file("points.csv")}},
      {"synth waves NaN frequency",
       "synth waves --out '" + dir.file("sw") + "' --frequency-hz nan",
       {"--frequency-hz"}},
      {"synth waves negative depth",
       "synth waves --out '" + dir.file("sw") + "' --water-depth-m -1",
       {"--water-depth-m"}},
      {"synth video Inf thickness",
       "synth video --out '" + dir.file("sv") + "' --h-eq-m inf",
       {"--h-eq-m"}},
      {"synth video zero fps", "synth video --out '" + dir.file("sv") + "' --fps 0", {"--fps"}},
      {"synth video NaN heave",
       "synth video --out '" + dir.file("sv") + "' --heave-m nan",
       {"--heave-m"}},
      {"synth video NaN barrier",
       "synth video --out '" + dir.file("sv") + "' --barrier-x-m nan",
       {"--barrier-x-m"}},
      {"synth video Inf boundary speed",
       "synth video --out '" + dir.file("sv") + "' --boundary-speed-m-per-s inf",
       {"--boundary-speed-m-per-s"}},
  };
  expect_refused(cases, dir);
  EXPECT_FALSE(fs::exists(dir.file("c.yaml")));
  EXPECT_FALSE(fs::exists(dir.file("sv/side_window.avi")));
}
