#pragma once
// A fast reader for long transducer records: `time_s` plus numeric channel columns. Same
// rules and messages as core's read_csv ('#' comments, blank lines, header names, file/line/
// column in every error; empty or "nan" channel cells are NaN, time must be finite and
// strictly increasing), but one pre-sized read of the file and pre-reserved columns: on this
// platform fresh memory pages are costly, and core's reader grows its buffers step by step
// (see docs/waves.md, "Speed").

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace wavetank::transducers {

struct RecordTable {
  std::string path;
  std::vector<std::string> header;           // header[0] == "time_s"
  std::vector<std::vector<double>> columns;  // columns[0] is time_s
  /// File line (1-based) of data row `row`, for messages.
  std::size_t line_of_row(std::size_t row) const;
  std::size_t rows() const { return columns.empty() ? 0 : columns[0].size(); }

  // (first row, its file line) wherever skipped lines break the row -> line progression.
  std::vector<std::pair<std::size_t, std::size_t>> line_breaks;
};

/// Reads `path`; throws InputError(file, "line L, column 'name'", problem) on bad content.
RecordTable read_record_csv(const std::string& path);

}  // namespace wavetank::transducers
