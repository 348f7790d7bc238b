#pragma once
// Errors of the toolkit. Library code throws; apps/ catches once and maps to exit codes:
// InputError -> 2 (bad input or usage), NumericalError -> 3 (instability, NaN, no convergence),
// anything else -> 1 (internal error).

#include <stdexcept>
#include <string>

namespace wavetank {

inline constexpr int kExitOk = 0;
inline constexpr int kExitInternal = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitNumerical = 3;

/// Bad input: names the file, the line/field and what was expected.
class InputError : public std::runtime_error {
 public:
  /// `file` may be empty for command-line input; `field` is e.g. "line 12, column 'time_s'"
  /// or "wave.frequency_hz"; `problem` says what is wrong and what was expected.
  InputError(std::string file, std::string field, std::string problem);

  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  std::string field_;
  std::string problem_;
};

/// Numerical trouble detected: carries a diagnosis and the state that caused it.
class NumericalError : public std::runtime_error {
 public:
  NumericalError(std::string diagnosis, std::string state);

  const std::string& diagnosis() const { return diagnosis_; }
  const std::string& state() const { return state_; }

 private:
  std::string diagnosis_;
  std::string state_;
};

/// Throws NumericalError when `value` is not finite; `what` names the quantity.
void require_finite(double value, const std::string& what, const std::string& state = "");

}  // namespace wavetank
