#include "core/csv.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iterator>
#include <memory>
#include <thread>

#include "core/error.hpp"
#include "core/parallel.hpp"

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

// Powers of ten that are exact doubles: 5^22 < 2^53 < 5^23.
constexpr double kExactPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                  1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                  1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
constexpr int kMaxExactPow10 = 22;
// Integers up to 2^53 are exact doubles.
constexpr std::uint64_t kMaxExactInteger = std::uint64_t(1) << 53;
// 19 decimal digits always fit a uint64 (10^19 - 1 < 2^64).
constexpr int kMaxFastDigits = 19;
// Exponents of more digits than this are left to std::from_chars (the fast path needs 2).
constexpr int kMaxFastExponentDigits = 4;

bool is_digit(char c) { return static_cast<unsigned char>(c - '0') < 10; }

// Eight digits at p (at least eight bytes readable) as one number, read as a little-endian
// word: false when a byte is not a digit. Bytes 0x30-0x39 are the ones whose high nibble is 3
// before and after adding 6 (0x3a-0x3f become 0x40-0x45); then pairs, quads and the octet
// are combined by multiplies that carry nothing across lanes (at most 99, 9999, 99999999).
[[gnu::always_inline]] inline bool eight_digits(const char* p, std::uint64_t& value) {
  if constexpr (std::endian::native != std::endian::little) return false;
  constexpr std::uint64_t kHighNibbles = 0xF0F0F0F0F0F0F0F0, kZeros = 0x3030303030303030;
  std::uint64_t v = 0;
  std::memcpy(&v, p, sizeof v);
  if ((v & kHighNibbles) != kZeros || ((v + 0x0606060606060606) & kHighNibbles) != kZeros)
    return false;
  v -= kZeros;
  v = (v * 10 + (v >> 8)) & 0x00FF00FF00FF00FF;
  v = (v * 100 + (v >> 16)) & 0x0000FFFF0000FFFF;
  value = (v * 10000 + (v >> 32)) & 0xFFFFFFFF;
  return true;
}

// Appends the digits at p to w (decimal); p moves past them. The first eight in one step when
// they are eight (a record's fraction digits often are), the rest one by one.
[[gnu::always_inline]] inline void read_digits(const char*& p, const char* last, std::uint64_t& w) {
  std::uint64_t octet = 0;
  if (last - p >= 8 && eight_digits(p, octet)) w = 100000000 * w + octet, p += 8;
  while (p < last && is_digit(*p)) w = 10 * w + std::uint64_t(*p++ - '0');
}

// The fast path of parse_double: the end of the number (value set), or nullptr for text it
// leaves to std::from_chars. Inlined into the row loop, where nearly every cell takes it.
[[gnu::always_inline]] inline const char* fast_decimal(const char* first, const char* last,
                                                       double& value) {
  // [-]digits[.digits][(e|E)[+|-]digits]; anything else (".5", "1.", "nan", "inf", a missing
  // exponent, too many digits) is std::from_chars's.
  const char* p = first;
  const bool negative = p < last && *p == '-';
  if (negative) ++p;
  std::uint64_t w = 0;
  const char* const integer = p;
  read_digits(p, last, w);
  if (p == integer) return nullptr;
  long digits = p - integer, fraction = 0;
  if (p < last && *p == '.') {
    const char* const after_point = ++p;
    read_digits(p, last, w);
    fraction = p - after_point;
    if (fraction == 0) return nullptr;
    digits += fraction;
  }
  int exponent = 0;
  if (p < last && (*p == 'e' || *p == 'E')) {
    const char* q = p + 1;
    const bool negative_exponent = q < last && *q == '-';
    if (q < last && (*q == '-' || *q == '+')) ++q;
    const char* const exponent_digits = q;
    while (q < last && is_digit(*q) && q - exponent_digits < kMaxFastExponentDigits)
      exponent = 10 * exponent + (*q++ - '0');
    if (q == exponent_digits || (q < last && is_digit(*q))) return nullptr;
    if (negative_exponent) exponent = -exponent;
    p = q;
  }
  const long power = exponent - fraction;
  if (digits > kMaxFastDigits || w > kMaxExactInteger || power < -kMaxExactPow10 ||
      power > kMaxExactPow10) {
    return nullptr;
  }
  const double magnitude =
      power < 0 ? double(w) / kExactPow10[-power] : double(w) * kExactPow10[power];
  value = negative ? -magnitude : magnitude;
  return p;
}

}  // namespace

std::from_chars_result parse_double(const char* first, const char* last, double& value) {
  if (const char* end = fast_decimal(first, last, value)) return {end, std::errc()};
  return std::from_chars(first, last, value);
}

namespace {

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
  auto [ptr, ec] = parse_double(first, last, value);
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

namespace {

// MADV_POPULATE_WRITE (Linux 5.14) where the C library's headers predate it.
#ifdef MADV_POPULATE_WRITE
constexpr int kMadvPopulateWrite = MADV_POPULATE_WRITE;
#else
constexpr int kMadvPopulateWrite = 23;
#endif
// MADV_COLLAPSE (Linux 6.1), likewise.
#ifdef MADV_COLLAPSE
constexpr int kMadvCollapse = MADV_COLLAPSE;
#else
constexpr int kMadvCollapse = 25;
#endif

}  // namespace

// Maps the pages of a fresh buffer in one call (transparent huge pages where the system
// allows them on request) instead of one page fault per 4 KB as the parse first writes them:
// a long record's columns are tens of MB, and page faults are dear on virtual machines.
// Advisory: an older kernel's EINVAL leaves the pages to be faulted in as before. The range
// starts at the page holding `data`: a buffer that huge_page_capacity sized starts 16 bytes
// into a huge page, which is one only if the advice covers all of it.
void prefault_pages(void* data, std::size_t bytes) {
  constexpr std::size_t kMinBytes = std::size_t(1) << 18;  // below, a few faults cost less
  if (bytes < kMinBytes) return;
  const auto page = static_cast<std::uintptr_t>(::sysconf(_SC_PAGESIZE));
  const auto first = reinterpret_cast<std::uintptr_t>(data) & ~(page - 1);
  const auto last = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(page - 1);
  if (last <= first) return;
  void* at = reinterpret_cast<void*>(first);
  ::madvise(at, last - first, MADV_HUGEPAGE);
  // Huge pages now, also where a page is mapped already (the C library's header page of a
  // fresh allocation: with it the first huge page would otherwise be 512 faults of 4 KB).
  ::madvise(at, last - first, kMadvCollapse);
  ::madvise(at, last - first, kMadvPopulateWrite);
}

std::size_t huge_page_capacity(std::size_t count, std::size_t element_bytes) {
  constexpr std::size_t kHugePage = std::size_t(2) << 20;
  constexpr std::size_t kMinBytes = std::size_t(1) << 20;
  // glibc maps a request of r bytes as r + 16 rounded up to 16, then plus 8 rounded up to the
  // page: r = k huge pages - 32 is mapped as exactly k huge pages, which Linux (6.7 on) places
  // on a huge-page boundary; the data start 16 bytes in.
  constexpr std::size_t kMallocOverhead = 32;
  if (element_bytes == 0 || count > (std::size_t(-1) - kHugePage) / element_bytes) return count;
  const std::size_t bytes = count * element_bytes;
  if (bytes < kMinBytes) return count;
  const std::size_t pages = (bytes + kMallocOverhead + kHugePage - 1) / kHugePage;
  return (pages * kHugePage - kMallocOverhead) / element_bytes;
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

namespace {

// Records below this size are parsed by one thread: a thread's start costs more than it saves.
constexpr std::size_t kParallelMinBytes = std::size_t(1) << 20;

// What the data-row loop needs besides the table: column kinds and the increasing column.
struct RowLayout {
  std::vector<bool> is_text;
  std::size_t increasing = static_cast<std::size_t>(-1);
};

// The rows of one range of lines, written into the table's columns from row `row0` on (the
// columns are sized beforehand to at least row0 + the range's line count).
struct RowRange {
  std::size_t row0 = 0;
  std::size_t rows = 0;  // rows parsed
  // (row relative to row0, its file line) wherever skipped lines break the progression.
  std::vector<std::pair<std::size_t, std::size_t>> line_breaks;
  bool skipped_at_end = false;  // whether the range's last line was skipped
};

// The line at p (without its '\n'); p moves past it.
std::string_view next_line(const char*& p, const char* end) {
  const char* eol = static_cast<const char*>(std::memchr(p, '\n', std::size_t(end - p)));
  if (eol == nullptr) eol = end;
  const std::string_view line(p, std::size_t(eol - p));
  p = eol + 1;
  return line;
}

// Line count (a last line without '\n' counts: an upper bound on the rows) of [p, end) and
// whether it holds a NUL byte, in one pass of 16 bytes a step (SSE2, part of x86-64).
struct LineScan {
  std::size_t lines = 0;
  bool nul = false;
};

LineScan scan_lines(const char* p, const char* const end) {
  LineScan scan;
  if (p >= end) return scan;
  const bool unterminated = end[-1] != '\n';
#ifdef __SSE2__
  const __m128i newline = _mm_set1_epi8('\n'), zero = _mm_setzero_si128();
  __m128i nul = zero;
  while (end - p >= 16) {
    // Per byte lane, at most 255 steps before the lane counts are summed (one step adds 1).
    const std::size_t steps = std::min<std::size_t>(255, std::size_t(end - p) / 16);
    __m128i counts = zero;
    for (std::size_t i = 0; i < steps; ++i, p += 16) {
      const __m128i bytes = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
      counts = _mm_sub_epi8(counts, _mm_cmpeq_epi8(bytes, newline));
      nul = _mm_or_si128(nul, _mm_cmpeq_epi8(bytes, zero));
    }
    const __m128i sums = _mm_sad_epu8(counts, zero);  // two 64-bit lane sums
    scan.lines += std::size_t(_mm_cvtsi128_si64(sums)) +
                  std::size_t(_mm_cvtsi128_si64(_mm_unpackhi_epi64(sums, sums)));
  }
  scan.nul = _mm_movemask_epi8(nul) != 0;
#endif
  for (; p < end; ++p) scan.lines += *p == '\n', scan.nul = scan.nul || *p == '\0';
  scan.lines += unterminated ? 1 : 0;
  return scan;
}

bool has_nul(const char* p, const char* end) {
  return p < end && std::memchr(p, '\0', std::size_t(end - p)) != nullptr;
}

// Sizes the table's columns (numeric or text, by kind) [from, to) to `rows`, each in one
// allocation mapped at once (huge pages where possible: a long record's columns are MB).
void size_columns(CsvTable& table, const RowLayout& layout, std::size_t from, std::size_t to,
                  std::size_t rows) {
  for (std::size_t c = from; c < to; ++c) {
    if (layout.is_text[c]) {
      table.text[c].resize(rows);
    } else {
      reserve_mapped(table.numeric[c], rows);
      table.numeric[c].resize(rows);
    }
  }
}

// The data rows of [p, end) into the table's columns from range.row0 on. Lines are numbered
// from line_number + 1; `skipped` says whether the line before p was skipped (so the next row
// starts a line break).
void parse_rows(const char* p, const char* const end, std::size_t line_number, bool skipped,
                const RowLayout& layout, const CsvOptions& options, CsvTable& table,
                RowRange& range) {
  const std::size_t ncol = table.header.size();
  const std::string& path = table.path;
  std::vector<double*> numeric(ncol, nullptr);
  std::vector<std::string*> text(ncol, nullptr);
  for (std::size_t c = 0; c < ncol; ++c)
    numeric[c] = table.numeric[c].data(), text[c] = table.text[c].data();
  std::size_t row = range.row0;
  // Whether `value` may follow the increasing column's rows so far (strictly above the last
  // one of this range; across ranges the caller checks).
  const auto increases = [&](const double* column, double value) {
    return row == range.row0 || value > column[row - 1];
  };
  while (p < end) {
    const std::string_view line = next_line(p, end);
    ++line_number;
    if (is_skipped_line(line)) {
      skipped = true;
      continue;
    }
    if (skipped) range.line_breaks.emplace_back(row - range.row0, line_number);
    skipped = false;
    std::size_t start = 0;
    for (std::size_t c = 0; c < ncol; ++c) {
      const bool last = c + 1 == ncol;
      if (!layout.is_text[c] && start < line.size()) {
        // Fast path: a short decimal (fast_decimal) that starts the cell and ends at its comma
        // (or the line's end for the last cell) is the cell, untrimmed; anything else takes
        // the strict path (from_chars for the other number forms).
        const char* first = line.data() + start;
        const char* const line_end = line.data() + line.size();
        if (*first != ' ' && *first != '\t' && *first != '+') {
          double value = 0.0;
          const char* const ptr = fast_decimal(first, line_end, value);
          if (ptr != nullptr && (last ? ptr == line_end : ptr != line_end && *ptr == ',') &&
              std::isfinite(value) && (c != layout.increasing || increases(numeric[c], value))) {
            numeric[c][row] = value;
            start = std::size_t(ptr - line.data()) + 1;
            continue;
          }
        }
      }
      const std::size_t comma = line.find(',', start);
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
      if (layout.is_text[c]) {
        text[c][row] = strip_quotes(cell);
        continue;
      }
      const double value = parse_number(cell, table, options, line_number, c);
      if (c == layout.increasing && !increases(numeric[c], value)) {
        throw InputError(path, line_field(line_number, table.header[c]),
                         "not increasing (" + std::string(trim(cell)) + " after previous row)");
      }
      numeric[c][row] = value;
    }
    ++row;
  }
  range.rows = row - range.row0;
  range.skipped_at_end = skipped;
}

// Moves the second range's rows (written from its row0 on) to follow the first range's, and
// its line breaks after the first's; false when the join is not what one pass would have
// given: the increasing column does not increase across it (the caller then parses serially,
// for the one pass's exact error).
bool join_ranges(CsvTable& table, const RowLayout& layout, RowRange& first, const RowRange& second,
                 std::size_t second_first_line) {
  if (second.rows > 0 && first.rows > 0 && layout.increasing < table.numeric.size()) {
    const auto& column = table.numeric[layout.increasing];
    if (!(column[second.row0] > column[first.rows - 1])) return false;
  }
  if (second.row0 != first.rows) {  // skipped lines in the first range: close the gap
    for (std::size_t c = 0; c < table.header.size(); ++c) {
      const auto from = std::ptrdiff_t(second.row0), to = from + std::ptrdiff_t(second.rows);
      if (layout.is_text[c]) {
        auto& column = table.text[c];
        std::move(column.begin() + from, column.begin() + to,
                  column.begin() + std::ptrdiff_t(first.rows));
      } else {
        auto& column = table.numeric[c];
        std::copy(column.begin() + from, column.begin() + to,
                  column.begin() + std::ptrdiff_t(first.rows));
      }
    }
  }
  // The second range was parsed as if the line before it was skipped, so its first row starts
  // a break; it is one in a single pass only if a skipped line precedes that row.
  std::size_t first_break = 0;
  if (second.rows > 0 && !first.skipped_at_end &&
      second.line_breaks.front().second == second_first_line) {
    first_break = 1;
  }
  for (std::size_t b = first_break; b < second.line_breaks.size(); ++b)
    first.line_breaks.emplace_back(first.rows + second.line_breaks[b].first,
                                   second.line_breaks[b].second);
  first.skipped_at_end =
      second.rows > 0 ? second.skipped_at_end : first.skipped_at_end || second.skipped_at_end;
  first.rows += second.rows;
  return true;
}

// The parsed rows as the table's: row count, line breaks, columns cut to the rows.
void finish(CsvTable& table, RowRange& rows) {
  table.row_count = rows.rows;
  table.line_breaks = std::move(rows.line_breaks);
  for (auto& column : table.numeric)
    if (!column.empty()) column.resize(rows.rows);
  for (auto& column : table.text)
    if (!column.empty()) column.resize(rows.rows);
}

// The header and what follows from it: the layout, the columns present. Returns the start of
// the data lines (after the header line); line_number is the header's line.
const char* parse_head(std::string_view content, const CsvOptions& options, CsvTable& table,
                       RowLayout& layout, std::size_t& line_number) {
  const char* p = content.data();
  const char* const end = p + content.size();
  // The header: the first line that is not skipped.
  while (p < end) {
    const std::string_view line = next_line(p, end);
    ++line_number;
    if (!is_skipped_line(line)) {
      parse_header(line, line_number, table);
      break;
    }
  }
  const std::string& path = table.path;
  if (table.header.empty()) {
    throw InputError(path, "", "empty file, expected a header line and data rows");
  }
  for (const auto& name : table.header)
    layout.is_text.push_back(options.text_columns.count(name) > 0);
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
    layout.increasing = *c;
  }
  return std::min(p, end);
}

}  // namespace

CsvTable parse_csv(std::string_view content, const std::string& path, const CsvOptions& options) {
  CsvTable table;
  table.path = path;
  const auto binary = [&] {
    return InputError(path, "", "binary data (NUL byte), expected a text CSV file");
  };
  const char* const end = content.data() + content.size();
  RowLayout layout;
  std::size_t line_number = 0;
  const char* p = nullptr;
  try {
    p = parse_head(content, options, table, layout, line_number);
  } catch (const InputError&) {
    if (has_nul(content.data(), end)) throw binary();  // binary data is the first complaint
    throw;
  }
  if (has_nul(content.data(), p)) throw binary();
  // The first data row always starts a line break (so does every row after skipped lines).
  constexpr bool kSkippedBeforeFirstRow = true;
  const std::size_t ncol = table.header.size();
  // A long record is parsed in two halves, split at a line break, the second on its own
  // thread, each straight into the columns: the first half's rows from row 0, the second's
  // from the first half's line count (its rows at most); the halves are then joined in order,
  // so the table (and every error) is the one pass's. Columns are sized to the line count
  // first (lines counted, and NUL bytes looked for, by both threads, a half each).
  const char* split = nullptr;
  const std::size_t bytes = std::size_t(end - p);
  const std::size_t threads =
      options.threads > 0 ? options.threads : std::size_t(std::thread::hardware_concurrency());
  if (bytes >= kParallelMinBytes && threads >= 2) {
    const char* mid = p + bytes / 2;
    const char* eol = static_cast<const char*>(std::memchr(mid, '\n', std::size_t(end - mid)));
    if (eol != nullptr && eol + 1 < end) split = eol + 1;
  }
  RowRange all;
  if (split == nullptr) {
    const LineScan scan = scan_lines(p, end);
    if (scan.nul) throw binary();
    size_columns(table, layout, 0, ncol, scan.lines);
    parse_rows(p, end, line_number, kSkippedBeforeFirstRow, layout, options, table, all);
    finish(table, all);
    return table;
  }
  LineScan scan1, scan2;
  run_both(
      threads, [&] { scan1 = scan_lines(p, split); }, [&] { scan2 = scan_lines(split, end); });
  if (scan1.nul || scan2.nul) throw binary();
  const std::size_t lines1 = scan1.lines, lines2 = scan2.lines;
  run_both(
      threads, [&] { size_columns(table, layout, 0, ncol / 2, lines1 + lines2); },
      [&] { size_columns(table, layout, ncol / 2, ncol, lines1 + lines2); });
  RowRange second;
  second.row0 = lines1;
  std::exception_ptr second_error;
  run_both(
      threads,
      [&] {
        parse_rows(p, split, line_number, kSkippedBeforeFirstRow, layout, options, table, all);
      },
      [&] {
        try {
          parse_rows(split, end, line_number + lines1, kSkippedBeforeFirstRow, layout, options,
                     table, second);
        } catch (...) {
          second_error = std::current_exception();
        }
      });
  // The first half's error (thrown above) is the first in the file; after an error in the
  // second half, or across the join, one pass gives its exact message.
  if (second_error || !join_ranges(table, layout, all, second, line_number + lines1 + 1)) {
    all = RowRange{};
    parse_rows(p, end, line_number, kSkippedBeforeFirstRow, layout, options, table, all);
  }
  finish(table, all);
  return table;
}

}  // namespace wavetank
