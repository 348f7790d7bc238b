#pragma once
// The campaign's figures, drawn by gnuplot (core/gnuplot.hpp): the regression plot in the
// style of the paper's Figures 7, 9 and 10, a per-run panel, and twin against lab.

#include <nlohmann/json.hpp>

#include <cstddef>
#include <string>

#include "report/analysis.hpp"

namespace wavetank::report {

/// log10 h' against log10 S D': lab and twin points with error bars, the lab fit with its 95 %
/// confidence band, and the slope-2 line of the fixed-slope fit.
void draw_regression(const nlohmann::json& analysis, const std::string& png_path);

/// One run: transducer records (first channels, decimated) with the steady window; the
/// thickness history and boundary position x0(t) from video and twin. `csv_threads`: the
/// threads the records' CSV parse may use (CsvOptions::threads: the command's --threads; 0,
/// the caller does not say).
void draw_run(const RunRecord& run, const std::string& png_path, std::size_t csv_threads = 0);

/// Twin h_eq against lab h_eq with the 1:1 line.
void draw_twin_vs_lab(const nlohmann::json& analysis, const std::string& png_path);

}  // namespace wavetank::report
