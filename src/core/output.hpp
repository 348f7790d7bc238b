#pragma once
// Atomic outputs: data goes to a temporary file beside the target, is flushed, then renamed
// over it. A failure at any point leaves an existing target untouched and no partial file.

#include <nlohmann/json.hpp>

#include <string>
#include <string_view>

namespace wavetank {

/// Writes `content` to `path` atomically; throws InputError naming the path on failure
/// (unwritable directory, disk full).
void write_text_atomic(const std::string& path, const std::string& content);

/// Writes `value` as indented JSON atomically. NaN/Inf numbers are written as null.
void write_json_atomic(const std::string& path, const nlohmann::json& value);

/// The number at `key` of `object`, NaN where it is null (a NaN written by write_json_atomic),
/// missing, not a number, or `object` is not an object: for reading results back.
double number_or_nan(const nlohmann::json& object, std::string_view key);

/// Creates a directory (and parents); throws InputError naming it if that fails.
void ensure_directory(const std::string& path);

/// A path relative to the directory holding `file` (absolute paths are returned unchanged).
std::string resolve_beside(const std::string& file, const std::string& relative);

}  // namespace wavetank
