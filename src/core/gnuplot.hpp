#pragma once
// Figures through gnuplot (Debian's gnuplot-nox, pngcairo terminal): data files and a script
// are written to a scratch directory, gnuplot runs there, and the PNG is moved into place
// atomically. Any part may draw its own diagnostic figure this way.

#include <string>
#include <vector>

namespace wavetank {

struct PlotFile {
  std::string name;     // file name the script refers to, e.g. "records.dat"
  std::string content;  // whitespace-separated columns, blank lines between data blocks
};

struct PlotSize {
  int width_px = 1000;
  int height_px = 640;
};

/// True if a gnuplot executable is on PATH.
bool gnuplot_available();

/// Runs `script` (gnuplot commands without terminal/output lines) with `files` beside it and
/// writes the figure to `png_path` atomically. Throws InputError if gnuplot is missing or fails
/// (the message carries gnuplot's own error text).
void render_png(const std::string& script, const std::vector<PlotFile>& files,
                const std::string& png_path, PlotSize size = {});

/// Quotes a string for use inside a gnuplot single-quoted string.
std::string gnuplot_quote(const std::string& text);

}  // namespace wavetank
