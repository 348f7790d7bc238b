#pragma once
// Strict CSV reader: a header line, '#' comment lines, blank lines skipped, numeric cells
// parsed with std::from_chars. Errors name the file, the line and the column. Fast enough for
// long transducer records (tens of MB): the file is mapped, not copied, columns are sized once
// from a line count (in huge pages where possible), a record of 1 MB or more is parsed in two
// halves on two threads straight into them (when the caller allows two threads), and row ->
// line numbers are kept as a short list of breaks.

#include <charconv>
#include <cstddef>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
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
  /// Threads the parse may use: a record of 1 MB or more is parsed in two halves on two threads
  /// when this is 2 or more, on the calling thread alone when it is 1 (the table is the same
  /// either way). 0: the caller does not say, two where the machine has two cores or more.
  std::size_t threads = 0;
};

struct CsvTable {
  std::string path;
  std::vector<std::string> header;
  /// numeric[c] holds column c when it is numeric, else is empty.
  std::vector<std::vector<double>> numeric;
  /// text[c] holds column c when it is a text column, else is empty.
  std::vector<std::vector<std::string>> text;
  /// Number of data rows.
  std::size_t row_count = 0;
  /// (first row, its file line) wherever skipped lines break the row -> line progression.
  std::vector<std::pair<std::size_t, std::size_t>> line_breaks;

  std::size_t rows() const { return row_count; }
  /// The file line (1-based) of data row `row`, for error messages.
  std::size_t line_of_row(std::size_t row) const;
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

/// std::from_chars(first, last, value) for a double (chars_format::general): the same value, bit
/// for bit, and the same end and error. Faster on the short decimals of transducer records: at
/// most 19 digits and a power of ten within 1e+-22 are converted with one exact product or
/// quotient (both operands are exact doubles, so the one rounding is the correct one); any other
/// text is handed to std::from_chars.
std::from_chars_result parse_double(const char* first, const char* last, double& value);

/// Maps the pages of a fresh buffer of `bytes` in one call (transparent huge pages where the
/// system allows them on request) instead of a page fault per 4 KB at first write: for buffers
/// of long records (tens of MB), where page faults are dear on virtual machines. Advisory: does
/// nothing below 256 KB or where the kernel does not know the calls. The page holding `data`
/// is included (its other bytes are left as they are).
void prefault_pages(void* data, std::size_t bytes);

/// The capacity to reserve for `count` elements of `element_bytes` (a divisor of 32) so that a
/// buffer of 1 MB or more fills whole 2 MB huge pages: the C library maps such a request
/// (whole huge pages less its 16-byte header and rounding) on a huge-page boundary, where the
/// kernel can back every page of it with huge pages. Smaller counts are returned as they are.
std::size_t huge_page_capacity(std::size_t count, std::size_t element_bytes);

/// Reserves room for `count` elements in `v` (empty) in huge-page-sized allocations and maps
/// it at once (huge_page_capacity, prefault_pages): a buffer of a long record costs then a few
/// faults instead of one per 4 KB page, which on virtual machines cost more than the data's
/// processing. Does not change v's size.
template <class T>
void reserve_mapped(std::vector<T>& v, std::size_t count) {
  v.reserve(huge_page_capacity(count, sizeof(T)));
  prefault_pages(v.data(), v.capacity() * sizeof(T));
}

/// Reads a whole file into a string; throws InputError if it cannot be read.
std::string read_file_text(const std::string& path);

}  // namespace wavetank
