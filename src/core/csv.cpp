#include "core/csv.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <memory>

#include "core/error.hpp"

namespace wavetank {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

bool is_skipped_line(std::string_view line) {
  std::string_view t = trim(line);
  return t.empty() || t.front() == '#';
}

std::string line_field(std::size_t line, const std::string& column) {
  return "line " + std::to_string(line) + ", column '" + column + "'";
}

std::string strip_quotes(std::string_view s) {
  s = trim(s);
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = s.substr(1, s.size() - 2);
  return std::string(s);
}

// Parses one numeric cell. Returns NaN for an allowed empty/nan cell.
double parse_number(std::string_view cell, const CsvTable& table, const CsvOptions& options,
                    std::size_t line, std::size_t column) {
  cell = trim(cell);
  if (!cell.empty() && cell.front() == '+') cell.remove_prefix(1);
  const auto fail = [&](const std::string& why) {
    throw InputError(table.path, line_field(line, table.header[column]), why);
  };
  if (cell.empty()) {
    if (options.allow_nan) return std::nan("");
    fail("empty cell, expected a number");
  }
  double value = 0.0;
  const char* first = cell.data();
  const char* last = cell.data() + cell.size();
  auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec == std::errc::result_out_of_range)
    fail("number '" + std::string(cell) + "' is out of range");
  if (ec != std::errc() || ptr != last) {
    fail("'" + std::string(cell) + "' is not a number");
  }
  if (std::isnan(value)) {
    if (!options.allow_nan) fail("NaN is not allowed here, expected a finite number");
  } else if (!std::isfinite(value)) {
    fail("infinite value, expected a finite number");
  }
  return value;
}

}  // namespace

std::optional<std::size_t> CsvTable::find(std::string_view name) const {
  for (std::size_t c = 0; c < header.size(); ++c) {
    if (header[c] == name) return c;
  }
  return std::nullopt;
}

const std::vector<double>& CsvTable::column(std::string_view name) const {
  auto c = find(name);
  if (!c) throw InputError(path, "column '" + std::string(name) + "'", "missing column");
  if (!text[*c].empty() || (numeric[*c].empty() && rows() > 0)) {
    throw InputError(path, "column '" + std::string(name) + "'", "expected a numeric column");
  }
  return numeric[*c];
}

const std::vector<std::string>& CsvTable::text_column(std::string_view name) const {
  auto c = find(name);
  if (!c) throw InputError(path, "column '" + std::string(name) + "'", "missing column");
  return text[*c];
}

std::string read_file_text(const std::string& path) {
  std::unique_ptr<FILE, int (*)(FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) throw InputError(path, "", "cannot open file for reading");
  // One allocation of the file's size and one read: long records are tens of MB, and growing
  // the buffer step by step costs more than parsing on machines where fresh pages are dear.
  struct stat info {};
  if (::fstat(::fileno(file.get()), &info) != 0 || S_ISDIR(info.st_mode)) {
    throw InputError(path, "", "is a directory, expected a file");
  }
  std::string content;
  if (S_ISREG(info.st_mode) && info.st_size > 0)
    content.resize(static_cast<std::size_t>(info.st_size));
  std::size_t filled =
      content.empty() ? 0 : std::fread(content.data(), 1, content.size(), file.get());
  content.resize(filled);
  char buffer[1 << 16];  // anything beyond the size seen (a growing file, a pipe)
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, file.get())) > 0) content.append(buffer, n);
  if (std::ferror(file.get())) throw InputError(path, "", "read error");
  return content;
}

CsvTable read_csv(const std::string& path, const CsvOptions& options) {
  return parse_csv(read_file_text(path), path, options);
}

CsvTable parse_csv(std::string_view content, const std::string& path, const CsvOptions& options) {
  CsvTable table;
  table.path = path;
  if (content.find('\0') != std::string_view::npos) {
    throw InputError(path, "", "binary data (NUL byte), expected a text CSV file");
  }
  std::size_t pos = 0;
  std::size_t line_number = 0;
  bool have_header = false;
  std::vector<bool> is_text;
  std::vector<std::string_view> cells;
  std::size_t increasing = static_cast<std::size_t>(-1);
  while (pos < content.size()) {
    std::size_t end = content.find('\n', pos);
    if (end == std::string_view::npos) end = content.size();
    std::string_view line = content.substr(pos, end - pos);
    pos = end + 1;
    ++line_number;
    if (is_skipped_line(line)) continue;
    cells.clear();
    std::size_t start = 0;
    while (true) {
      std::size_t comma = line.find(',', start);
      if (comma == std::string_view::npos) {
        cells.push_back(line.substr(start));
        break;
      }
      cells.push_back(line.substr(start, comma - start));
      start = comma + 1;
    }
    if (!have_header) {
      for (auto cell : cells) {
        std::string name = strip_quotes(cell);
        if (name.empty()) {
          throw InputError(path, "line " + std::to_string(line_number),
                           "empty column name in header");
        }
        if (table.find(name)) {
          throw InputError(path, "line " + std::to_string(line_number),
                           "duplicate column name '" + name + "'");
        }
        table.header.push_back(name);
        is_text.push_back(options.text_columns.count(name) > 0);
      }
      table.numeric.resize(table.header.size());
      table.text.resize(table.header.size());
      for (const auto& required : options.required_columns) {
        if (!table.find(required)) {
          throw InputError(path, "column '" + required + "'", "missing column in header");
        }
      }
      if (!options.increasing_column.empty()) {
        auto c = table.find(options.increasing_column);
        if (!c) {
          throw InputError(path, "column '" + options.increasing_column + "'",
                           "missing column in header");
        }
        increasing = *c;
      }
      have_header = true;
      // Reserve every column from the length of the first data line: one allocation each
      // instead of ~20 doublings for a long record.
      const std::size_t next_end = content.find('\n', pos);
      const std::size_t line_length = std::max<std::size_t>(
          1, (next_end == std::string_view::npos ? content.size() : next_end) - pos + 1);
      const std::size_t expected_rows =
          (content.size() - std::min(pos, content.size())) / line_length + 16;
      for (std::size_t c = 0; c < table.header.size(); ++c) {
        if (is_text[c])
          table.text[c].reserve(expected_rows);
        else
          table.numeric[c].reserve(expected_rows);
      }
      table.line_of_row.reserve(expected_rows);
      continue;
    }
    if (cells.size() != table.header.size()) {
      throw InputError(path, "line " + std::to_string(line_number),
                       "has " + std::to_string(cells.size()) + " cells, expected " +
                           std::to_string(table.header.size()) + " as in the header");
    }
    for (std::size_t c = 0; c < cells.size(); ++c) {
      if (is_text[c]) {
        table.text[c].push_back(strip_quotes(cells[c]));
      } else {
        double value = parse_number(cells[c], table, options, line_number, c);
        if (c == increasing && !table.numeric[c].empty()) {
          double previous = table.numeric[c].back();
          if (!(value > previous)) {
            throw InputError(
                path, line_field(line_number, table.header[c]),
                "not increasing (" + std::string(trim(cells[c])) + " after previous row)");
          }
        }
        table.numeric[c].push_back(value);
      }
    }
    table.line_of_row.push_back(line_number);
  }
  if (!have_header) throw InputError(path, "", "empty file, expected a header line and data rows");
  return table;
}

}  // namespace wavetank
