#pragma once
// Strict CSV reader: a header line, '#' comment lines, blank lines skipped, numeric cells
// parsed with std::from_chars (fast: this is the bottleneck for long transducer records).
// Errors name the file, the line and the column.

#include <cstddef>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace wavetank {

struct CsvOptions {
  /// Columns read as text (e.g. "group"); all others must be numeric.
  std::set<std::string, std::less<>> text_columns;
  /// Allow empty or "nan" numeric cells (stored as NaN); infinities are always an error.
  bool allow_nan = false;
  /// When set, this column must be strictly increasing (e.g. "time_s").
  std::string increasing_column;
  /// Columns that must be present.
  std::vector<std::string> required_columns;
};

struct CsvTable {
  std::string path;
  std::vector<std::string> header;
  /// numeric[c] holds column c when it is numeric, else is empty.
  std::vector<std::vector<double>> numeric;
  /// text[c] holds column c when it is a text column, else is empty.
  std::vector<std::vector<std::string>> text;
  /// The file line (1-based) of each data row, for error messages.
  std::vector<std::size_t> line_of_row;

  std::size_t rows() const { return line_of_row.size(); }
  std::optional<std::size_t> find(std::string_view name) const;
  bool has(std::string_view name) const { return find(name).has_value(); }
  /// The numeric column `name`; throws InputError naming the file and column if absent.
  const std::vector<double>& column(std::string_view name) const;
  const std::vector<std::string>& text_column(std::string_view name) const;
};

/// Reads `path`; throws InputError on a missing/empty file, ragged rows, bad cells.
CsvTable read_csv(const std::string& path, const CsvOptions& options = {});
/// Parses CSV held in memory; `path` is used in messages only.
CsvTable parse_csv(std::string_view content, const std::string& path,
                   const CsvOptions& options = {});

/// Reads a whole file into a string; throws InputError if it cannot be read.
std::string read_file_text(const std::string& path);

}  // namespace wavetank
