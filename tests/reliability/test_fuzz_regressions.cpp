// Reproducers of the bugs the fuzz targets (tests/fuzz) and the bad-input battery found, fed
// to the library directly. Each asserts the contract: bad input ends in InputError naming
// the file (exit 2), never another exception (exit 1) or a crash. Bugs whose fix is owned by
// src/core or src/theory are marked WAVETANK_PENDING_FIX with the proposed fix
// (docs/reliability.md, "Crashes found").

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "battery.hpp"
#include "core/error.hpp"
#include "core/output.hpp"
#include "core/run_file.hpp"
#include "core/yaml_fields.hpp"
#include "support/cli.hpp"
#include "theory/fit_table.hpp"
#include "video/camera.hpp"

using wavetank::InputError;
using wavetank::testing::read_text;
using wavetank::testing::ScratchDir;
using wavetank::testing::source_path;
using wavetank::testing::write_text;

namespace {

// A file name component longer than NAME_MAX (255 on Linux): stat() fails ENAMETOOLONG.
const std::string kTooLongName(300, 'a');

// Files a run may refer to, so only the case under test can fail.
void write_run_companions(const ScratchDir& dir) {
  write_text(dir.file("transducers.csv"), "time_s,p1\n0,0\n0.1,1\n");
  write_text(dir.file("calibration.yaml"), "p1: {gain_pa_per_volt: 1000, offset_volt: 0}\n");
}

}  // namespace

// fuzz_yaml_map crash-3818020037a3...: a flow sequence used as a map key made finish()
// throw YAML::TypedBadConversion<std::string> from it->first.as<std::string>()
// (src/core/yaml_fields.cpp:195): exit 1 instead of 2.
TEST(FuzzRegression, YamlMapWithSequenceKeyIsInputError) {
  const std::string path = "fuzz.yaml";
  const std::string text = "water_depth_m: 0.5\nfloes: {shape: disc, [0, 1.2]: 4.0}\n";
  try {
    wavetank::YamlMap root = wavetank::YamlMap::parse(text, path);
    (void)root.number("water_depth_m");
    wavetank::YamlMap floes = root.map("floes");
    (void)floes.text_or("shape", "square");
    floes.finish();
    ADD_FAILURE() << "a map with a sequence as key was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(std::string(e.what()).find("floes"), std::string::npos) << e.what();
  } catch (const YAML::BadConversion& e) {
    WAVETANK_PENDING_FIX(true, "src/core/yaml_fields.cpp:195 (finish: non-scalar key)");
  }
}

// The same through read_run at the top level (fuzz_run_file with a complex key).
TEST(FuzzRegression, RunYamlWithSequenceKeyIsInputError) {
  ScratchDir dir;
  write_text(dir.file("run.yaml"),
             read_text(source_path("tests/fuzz/regressions/run_file/sequence_key.yaml")));
  try {
    (void)wavetank::read_run(dir.path().string());
    ADD_FAILURE() << "a run.yaml with a sequence as key was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), dir.file("run.yaml"));
    EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos) << e.what();
  } catch (const YAML::BadConversion& e) {
    WAVETANK_PENDING_FIX(true, "src/core/yaml_fields.cpp:195 (finish: non-scalar key)");
  }
}

// transducers.file with a 300-character name: std::filesystem::exists throws
// filesystem_error (ENAMETOOLONG) in require_file (src/core/run_file.cpp:24): exit 1.
TEST(FuzzRegression, RunYamlWithOverlongFileNameIsInputError) {
  ScratchDir dir;
  write_run_companions(dir);
  write_text(dir.file("run.yaml"), "water_depth_m: 0.5\ntransducers: {file: " + kTooLongName +
                                       ", units: pascal, x_m: [1]}\n");
  try {
    (void)wavetank::read_run(dir.path().string());
    ADD_FAILURE() << "a transducer file that cannot exist was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), dir.file("run.yaml"));
    EXPECT_NE(e.field().find("transducers.file"), std::string::npos) << e.what();
  } catch (const std::filesystem::filesystem_error& e) {
    WAVETANK_PENDING_FIX(true, "src/core/run_file.cpp:24 (require_file: exists(path, ec))");
  }
}

// read_run given an overlong path: fs::is_directory / fs::exists throw
// (src/core/run_file.cpp:19 and :32).
TEST(FuzzRegression, OverlongRunPathIsInputError) {
  ScratchDir dir;
  const std::string path = dir.file(kTooLongName);
  try {
    (void)wavetank::read_run(path);
    ADD_FAILURE() << "a run path that cannot exist was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(e.file().find(kTooLongName), std::string::npos) << e.what();
  } catch (const std::filesystem::filesystem_error& e) {
    WAVETANK_PENDING_FIX(true, "src/core/run_file.cpp:19,32 (is_directory/exists with ec)");
  }
}

// An output path with an overlong directory name: fs::is_directory throws in
// write_text_atomic (src/core/output.cpp:19): `--json` exits 1 instead of 2.
TEST(FuzzRegression, OverlongOutputPathIsInputError) {
  ScratchDir dir;
  const std::string path = dir.file(kTooLongName + "/result.json");
  try {
    wavetank::write_text_atomic(path, "{}\n");
    ADD_FAILURE() << "wrote to a path that cannot exist";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
  } catch (const std::filesystem::filesystem_error& e) {
    WAVETANK_PENDING_FIX(true, "src/core/output.cpp:19 (is_directory(dir, ec))");
  }
  EXPECT_EQ(wavetank::testing::stray_files(dir.path(), ""), "");
}

// A fit table of finite positive numbers whose k h overflows double: y = log10(k h) = inf,
// the slope is NaN, and `fit` exited 0 with nulls (a silent NaN, DESIGN.md forbids it).
// Truth: 1e200 * 1e200 = inf in IEEE double, while A k^2 D = 1e-300*1e200*1e200*1e-100 = 1.
TEST(FuzzRegression, FitTableOverflowIsRefusedNotSilentNaN) {
  const std::string path = source_path("tests/fuzz/regressions/fit_table/overflow_silent_nan.csv");
  bool silent_nan = false;
  try {
    const auto table = wavetank::theory::read_fit_table(path);
    const auto fit = wavetank::theory::fit_table_json(table);
    silent_nan = !std::isfinite(fit["slope"].get<double>());
    if (!silent_nan) ADD_FAILURE() << "overflowing table gave a finite slope " << fit["slope"];
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(e.field().find("line"), std::string::npos) << e.what();
  } catch (const wavetank::NumericalError&) {
    SUCCEED() << "refused as a numerical failure (exit 3) is acceptable";
  }
  WAVETANK_PENDING_FIX(silent_nan,
                       "src/theory/fit_table.cpp:49 (check log10(A k^2 D), log10(k h) finite)");
}

// fuzz_fit_table crash-99fa3f19b423...: a group name with a byte that is not UTF-8 (0xC9
// here, from a lab file in Latin-1) made nlohmann's dump throw type_error 316 inside
// write_json_atomic (src/core/output.cpp:65): `fit --json` exited 1. Either outcome is right:
// refuse the table naming the line and column 'group', or write valid JSON.
TEST(FuzzRegression, FitGroupNameNotUtf8IsRefusedOrWrittenAsValidJson) {
  ScratchDir dir;
  const std::string path = dir.file("latin1.csv");
  write_text(path,
             "amplitude_m,wavelength_m,floe_diameter_m,thickness_m,group\n"
             "0.02,2.0,0.05,0.010,r\xc9sum\xc9\n0.03,2.0,0.05,0.020,a\n0.04,1.5,0.05,0.030,a\n");
  try {
    const auto fit = wavetank::theory::fit_table_json(wavetank::theory::read_fit_table(path));
    wavetank::write_json_atomic(dir.file("fit.json"), fit);
    EXPECT_TRUE(nlohmann::json::accept(read_text(dir.file("fit.json"))));
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(e.field().find("group"), std::string::npos) << e.what();
  } catch (const nlohmann::json::type_error& e) {
    WAVETANK_PENDING_FIX(e.id == 316,
                         "src/core/output.cpp:65 (dump with error_handler_t::replace) or "
                         "src/core/csv.cpp (refuse non-UTF-8 text cells)");
    ADD_FAILURE() << e.what();
  }
}

// fuzz_run_file crash-a0d56c66cba5...: without a floes: section the default floe density
// (900 kg/m^3) is never checked against water_density_kg_m3 (allowed from 500): a run with
// floes denser than its water was accepted. The check in the floes block of
// src/core/run_file.cpp must also run for the defaults.
TEST(FuzzRegression, DefaultFloesMustBeLighterThanWater) {
  ScratchDir dir;
  write_text(dir.file("run.yaml"), "water_depth_m: 0.515\nwater_density_kg_m3: 515\n");
  try {
    const auto run = wavetank::read_run(dir.path().string());
    WAVETANK_PENDING_FIX(!(run.floes.density_kg_m3 < run.water_density_kg_m3),
                         "src/core/run_file.cpp floes block (check the defaults too)");
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), dir.file("run.yaml"));
    EXPECT_NE(std::string(e.what()).find("density"), std::string::npos) << e.what();
  }
}

// Same input: yaml-cpp keeps duplicate keys and node[key] returns the first, so a run.yaml
// with a key given twice silently used the first value. YAML 1.2 requires unique keys; the
// fix is a duplicate check in YamlMap::finish() (src/core/yaml_fields.cpp:193).
TEST(FuzzRegression, DuplicateKeyIsInputError) {
  ScratchDir dir;
  write_text(dir.file("run.yaml"), "water_depth_m: 0.515\nwater_depth_m: 0.56\n");
  bool accepted = false;
  try {
    (void)wavetank::read_run(dir.path().string());
    accepted = true;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), dir.file("run.yaml"));
    EXPECT_NE(std::string(e.what()).find("water_depth_m"), std::string::npos) << e.what();
  }
  WAVETANK_PENDING_FIX(accepted, "src/core/yaml_fields.cpp:193 (finish: refuse duplicate keys)");
}

// fuzz_camera crash-efb849e12d8a... (tests/fuzz/regressions/camera/top_level_not_a_map.yaml)
// and crash-8956b4ebe3f8... (top_level_list_of_maps.yaml, after a first fix that checked
// getFirstTopLevelNode(), which is the first element of a list top level):
// a camera file whose top level is not a map (only comments, a list, a scalar) made
// FileStorage::operator[] throw cv::Exception (isMap() assertion) out of read_camera
// (src/video/camera.cpp): exit 1 instead of 2.
TEST(FuzzRegression, CameraFileWhoseTopLevelIsNotAMapIsInputError) {
  ScratchDir dir;
  const std::vector<std::string> texts = {
      read_text(source_path("tests/fuzz/regressions/camera/top_level_not_a_map.yaml")),
      read_text(source_path("tests/fuzz/regressions/camera/top_level_list_of_maps.yaml")),
      read_text(source_path("tests/fuzz/regressions/camera/huge_matrix_rows.yaml")),
      "%YAML:1.0\n---\n- 1\n- 2\n",
      "%YAML:1.0\n--- 42\n",
      "%YAML:1.0\n",
      "%YAML:1.0\n- {image_width: 960}\n"};
  ASSERT_GT(texts[0].size(), 100u);
  for (std::size_t i = 0; i < texts.size(); ++i) {
    const std::string path = dir.file("camera" + std::to_string(i) + ".yaml");
    write_text(path, texts[i]);
    try {
      (void)wavetank::video::read_camera(path);
      ADD_FAILURE() << "case " << i << " accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), path) << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "case " << i << ": " << e.what();
    }
  }
}
