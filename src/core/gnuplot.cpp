#include "core/gnuplot.hpp"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <random>

#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/output.hpp"

namespace wavetank {
namespace fs = std::filesystem;

bool gnuplot_available() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

std::string gnuplot_quote(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '\'')
      out += "''";
    else
      out += c;
  }
  return out;
}

void render_png(const std::string& script, const std::vector<PlotFile>& files,
                const std::string& png_path, PlotSize size) {
  if (!gnuplot_available()) {
    throw InputError(png_path, "", "gnuplot is not installed (apt-get install gnuplot-nox)");
  }
  std::random_device rd;
  const fs::path dir = fs::temp_directory_path() /
                       ("wavetank-plot-" + std::to_string(::getpid()) + "-" + std::to_string(rd()));
  fs::create_directories(dir);
  struct Cleanup {
    fs::path dir;
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
  } cleanup{dir};
  for (const auto& f : files) write_text_atomic((dir / f.name).string(), f.content);
  const std::string header = "set terminal pngcairo enhanced font 'Sans,11' size " +
                             std::to_string(size.width_px) + "," + std::to_string(size.height_px) +
                             "\nset output 'figure.png'\n";
  write_text_atomic((dir / "figure.gp").string(), header + script + "\nunset output\n");
  const std::string command = "cd '" + dir.string() + "' && gnuplot figure.gp >gnuplot.log 2>&1";
  const int status = std::system(command.c_str());
  if (status != 0 || !fs::exists(dir / "figure.png")) {
    std::string log;
    try {
      log = read_file_text((dir / "gnuplot.log").string());
    } catch (const InputError&) {
    }
    throw InputError(png_path, "", "gnuplot failed: " + log.substr(0, 2000));
  }
  write_text_atomic(png_path, read_file_text((dir / "figure.png").string()));
}

}  // namespace wavetank
