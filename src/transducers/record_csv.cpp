#include "transducers/record_csv.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <memory>

#include "core/error.hpp"

namespace wavetank::transducers {
namespace {

// Reserve a little more than the first data line predicts: numbers vary in length.
constexpr double kRowReserveMargin = 1.1;

bool blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

std::string field(std::size_t line, const std::string& column) {
  return "line " + std::to_string(line) + ", column '" + column + "'";
}

}  // namespace

std::size_t RecordTable::line_of_row(std::size_t row) const {
  auto it = std::upper_bound(line_breaks.begin(), line_breaks.end(), row,
                             [](std::size_t r, const auto& b) { return r < b.first; });
  if (it == line_breaks.begin()) return row + 1;
  --it;
  return it->second + (row - it->first);
}

RecordTable read_record_csv(const std::string& path) {
  RecordTable t;
  t.path = path;
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) throw InputError(path, "", "cannot open file for reading");
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw InputError(path, "", "not a regular file");
  }
  const std::size_t size = std::size_t(st.st_size);
  if (size == 0) {
    ::close(fd);
    throw InputError(path, "", "empty file, expected a header line and data rows");
  }
  // Map the file (read-only, pre-faulted): the page cache is parsed in place, no copy.
  void* mapped = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
  ::close(fd);
  if (mapped == MAP_FAILED) throw InputError(path, "", "cannot map the file for reading");
  struct Unmap {
    void* at;
    std::size_t size;
    ~Unmap() {
      if (at) ::munmap(at, size);
    }
  } unmap{mapped, size};
  const char* p = static_cast<const char*>(unmap.at);
  const char* const end = p + size;
  if (std::memchr(p, '\0', size))
    throw InputError(path, "", "binary data (NUL byte), expected a text CSV file");

  std::size_t line = 0;
  bool have_header = false;
  bool skipped_since_last_row = false;
  std::size_t ncol = 0;
  while (p < end) {
    const char* eol = static_cast<const char*>(std::memchr(p, '\n', std::size_t(end - p)));
    if (!eol) eol = end;
    ++line;
    const char* q = p;
    while (q < eol && blank(*q)) ++q;
    if (q == eol || *q == '#') {
      p = eol + 1;
      skipped_since_last_row = true;
      continue;
    }
    if (!have_header) {
      const char* cell = p;
      while (true) {
        const char* comma =
            static_cast<const char*>(std::memchr(cell, ',', std::size_t(eol - cell)));
        const char* cell_end = comma ? comma : eol;
        std::string_view name(cell, std::size_t(cell_end - cell));
        while (!name.empty() && (name.front() == ' ' || name.front() == '\t'))
          name.remove_prefix(1);
        while (!name.empty() && blank(name.back())) name.remove_suffix(1);
        if (name.size() >= 2 && name.front() == '"' && name.back() == '"')
          name = name.substr(1, name.size() - 2);
        if (name.empty())
          throw InputError(path, "line " + std::to_string(line), "empty column name in header");
        if (std::find(t.header.begin(), t.header.end(), name) != t.header.end()) {
          throw InputError(path, "line " + std::to_string(line),
                           "duplicate column name '" + std::string(name) + "'");
        }
        t.header.emplace_back(name);
        if (!comma) break;
        cell = comma + 1;
      }
      if (t.header[0] != "time_s") {
        throw InputError(path, "line " + std::to_string(line),
                         "first column must be 'time_s', found '" + t.header[0] + "'");
      }
      ncol = t.header.size();
      t.columns.resize(ncol);
      have_header = true;
      // Reserve from the length of the first data line.
      const char* next = eol + 1;
      const char* next_eol =
          next < end ? static_cast<const char*>(std::memchr(next, '\n', std::size_t(end - next)))
                     : nullptr;
      const std::size_t first_len = next_eol ? std::size_t(next_eol - next) + 1 : 0;
      if (first_len > 1) {
        const auto rows =
            std::size_t(kRowReserveMargin * double(end - next) / double(first_len)) + 16;
        for (auto& c : t.columns) c.reserve(rows);
      }
      p = eol + 1;
      skipped_since_last_row = true;  // so the first data row records its line
      continue;
    }
    if (skipped_since_last_row) t.line_breaks.emplace_back(t.rows(), line);
    skipped_since_last_row = false;
    const char* c = p;
    for (std::size_t col = 0; col < ncol; ++col) {
      while (c < eol && (*c == ' ' || *c == '\t')) ++c;
      if (c < eol && *c == '+') ++c;
      double value = 0.0;
      const char* cell_end = c;
      while (cell_end < eol && *cell_end != ',') ++cell_end;
      const char* trimmed = cell_end;
      while (trimmed > c && blank(trimmed[-1])) --trimmed;
      if (trimmed == c) {
        if (col == 0)
          throw InputError(path, field(line, t.header[col]), "empty cell, expected a number");
        value = NAN;
      } else {
        auto [ptr, ec] = std::from_chars(c, trimmed, value);
        if (ec == std::errc::result_out_of_range) {
          throw InputError(path, field(line, t.header[col]),
                           "number '" + std::string(c, trimmed) + "' is out of range");
        }
        if (ec != std::errc() || ptr != trimmed) {
          throw InputError(path, field(line, t.header[col]),
                           "'" + std::string(c, trimmed) + "' is not a number");
        }
        if (std::isinf(value))
          throw InputError(path, field(line, t.header[col]),
                           "infinite value, expected a finite number");
        if (col == 0 && std::isnan(value))
          throw InputError(path, field(line, t.header[col]), "missing time");
      }
      if (col == 0 && !t.columns[0].empty() && !(value > t.columns[0].back())) {
        throw InputError(path, field(line, t.header[col]),
                         "not increasing (" + std::string(c, trimmed) + " after previous row)");
      }
      t.columns[col].push_back(value);
      const bool last = col + 1 == ncol;
      if (cell_end == eol && !last) {
        throw InputError(path, "line " + std::to_string(line),
                         "has " + std::to_string(col + 1) + " cells, expected " +
                             std::to_string(ncol) + " as in the header");
      }
      if (cell_end < eol && last) {
        std::size_t cells = ncol;
        for (const char* r = cell_end; r < eol; ++r) cells += *r == ',' ? 1 : 0;
        throw InputError(path, "line " + std::to_string(line),
                         "has " + std::to_string(cells) + " cells, expected " +
                             std::to_string(ncol) + " as in the header");
      }
      c = cell_end + 1;
    }
    p = eol + 1;
  }
  if (!have_header) throw InputError(path, "", "empty file, expected a header line and data rows");
  return t;
}

}  // namespace wavetank::transducers
