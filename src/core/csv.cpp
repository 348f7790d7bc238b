#include "core/csv.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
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
  // Messages are built out of line: inlined into the parse loop, GCC 12 warns falsely
  // (-Wrestrict) on the string concatenation.
  const auto fail = [&](const char* before, std::string_view quoted, const char* after)
      __attribute__((noinline, cold)) {
    std::string why = before;
    why.append(quoted).append(after);
    throw InputError(table.path, line_field(line, table.header[column]), why);
  };
  if (cell.empty()) {
    if (options.allow_nan) return std::nan("");
    fail("empty cell, expected a number", "", "");
  }
  double value = 0.0;
  const char* first = cell.data();
  const char* last = cell.data() + cell.size();
  auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec == std::errc::result_out_of_range) fail("number '", cell, "' is out of range");
  if (ec != std::errc() || ptr != last) {
    fail("'", cell, "' is not a number");
  }
  if (std::isnan(value)) {
    if (!options.allow_nan) fail("NaN is not allowed here, expected a finite number", "", "");
  } else if (!std::isfinite(value)) {
    fail("infinite value, expected a finite number", "", "");
  }
  return value;
}

}  // namespace

std::size_t CsvTable::line_of_row(std::size_t row) const {
  auto it = std::upper_bound(line_breaks.begin(), line_breaks.end(), row,
                             [](std::size_t r, const auto& b) { return r < b.first; });
  if (it == line_breaks.begin()) return row + 1;
  --it;
  return it->second + (row - it->first);
}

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
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) throw InputError(path, "", "cannot open file for reading");
  struct stat info {};
  if (::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode) || info.st_size == 0) {
    ::close(fd);
    return parse_csv(read_file_text(path), path, options);  // its checks and messages
  }
  // Parse the page cache in place (mapped read-only, pre-faulted): a long record is tens of
  // MB, and a copy of it costs about as much as the parse.
  const auto size = static_cast<std::size_t>(info.st_size);
  void* mapped = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
  ::close(fd);
  if (mapped == MAP_FAILED) return parse_csv(read_file_text(path), path, options);
  struct Unmap {
    void* at;
    std::size_t size;
    ~Unmap() { ::munmap(at, size); }
  } unmap{mapped, size};
  return parse_csv(std::string_view(static_cast<const char*>(mapped), size), path, options);
}

namespace {

// The header line: names (quotes stripped), unique, non-empty.
void parse_header(std::string_view line, std::size_t line_number, CsvTable& table) {
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    const std::string name =
        strip_quotes(line.substr(start, comma == std::string_view::npos ? comma : comma - start));
    if (name.empty()) {
      throw InputError(table.path, "line " + std::to_string(line_number),
                       "empty column name in header");
    }
    if (table.find(name)) {
      throw InputError(table.path, "line " + std::to_string(line_number),
                       "duplicate column name '" + name + "'");
    }
    table.header.push_back(name);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
}

std::string cell_count_error(std::size_t cells, std::size_t expected) {
  return "has " + std::to_string(cells) + " cells, expected " + std::to_string(expected) +
         " as in the header";
}

}  // namespace

CsvTable parse_csv(std::string_view content, const std::string& path, const CsvOptions& options) {
  CsvTable table;
  table.path = path;
  if (std::memchr(content.data(), '\0', content.size()) != nullptr) {
    throw InputError(path, "", "binary data (NUL byte), expected a text CSV file");
  }
  const char* p = content.data();
  const char* const end = p + content.size();
  std::size_t line_number = 0;
  bool have_header = false;
  bool skipped_since_last_row = true;  // so the first data row records its line
  std::vector<bool> is_text;
  std::size_t increasing = static_cast<std::size_t>(-1);
  std::size_t ncol = 0;
  while (p < end) {
    const char* eol = static_cast<const char*>(std::memchr(p, '\n', std::size_t(end - p)));
    if (eol == nullptr) eol = end;
    const std::string_view line(p, std::size_t(eol - p));
    p = eol + 1;
    ++line_number;
    if (is_skipped_line(line)) {
      skipped_since_last_row = true;
      continue;
    }
    if (!have_header) {
      parse_header(line, line_number, table);
      ncol = table.header.size();
      for (const auto& name : table.header) is_text.push_back(options.text_columns.count(name) > 0);
      table.numeric.resize(ncol);
      table.text.resize(ncol);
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
      // Reserve every column from the length of the first data line (plus a margin: numbers
      // vary in length): one allocation each instead of ~20 doublings for a long record.
      const char* next_eol =
          p < end ? static_cast<const char*>(std::memchr(p, '\n', std::size_t(end - p))) : nullptr;
      const std::size_t first_length = next_eol ? std::size_t(next_eol - p) + 1 : 0;
      if (first_length > 1) {
        constexpr double kRowReserveMargin = 1.1;
        const auto rows =
            std::size_t(kRowReserveMargin * double(end - p) / double(first_length)) + 16;
        for (std::size_t c = 0; c < ncol; ++c) {
          if (is_text[c])
            table.text[c].reserve(rows);
          else
            table.numeric[c].reserve(rows);
        }
      }
      continue;
    }
    if (skipped_since_last_row) table.line_breaks.emplace_back(table.row_count, line_number);
    skipped_since_last_row = false;
    std::size_t start = 0;
    for (std::size_t c = 0; c < ncol; ++c) {
      const std::size_t comma = line.find(',', start);
      const bool last = c + 1 == ncol;
      if (comma == std::string_view::npos && !last) {
        throw InputError(path, "line " + std::to_string(line_number),
                         cell_count_error(c + 1, ncol));
      }
      if (comma != std::string_view::npos && last) {
        const auto extra = std::count(line.begin() + std::ptrdiff_t(comma), line.end(), ',');
        throw InputError(path, "line " + std::to_string(line_number),
                         cell_count_error(ncol + std::size_t(extra), ncol));
      }
      const std::string_view cell =
          line.substr(start, comma == std::string_view::npos ? comma : comma - start);
      start = comma + 1;
      if (is_text[c]) {
        table.text[c].push_back(strip_quotes(cell));
        continue;
      }
      const double value = parse_number(cell, table, options, line_number, c);
      if (c == increasing && !table.numeric[c].empty() && !(value > table.numeric[c].back())) {
        throw InputError(path, line_field(line_number, table.header[c]),
                         "not increasing (" + std::string(trim(cell)) + " after previous row)");
      }
      table.numeric[c].push_back(value);
    }
    ++table.row_count;
  }
  if (!have_header) throw InputError(path, "", "empty file, expected a header line and data rows");
  return table;
}

}  // namespace wavetank
