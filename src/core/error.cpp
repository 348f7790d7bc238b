#include "core/error.hpp"

#include <cmath>

namespace wavetank {
namespace {

std::string compose_input_message(const std::string& file, const std::string& field,
                                  const std::string& problem) {
  std::string message;
  if (!file.empty()) message += file + ": ";
  if (!field.empty()) message += field + ": ";
  return message + problem;
}

}  // namespace

InputError::InputError(std::string file, std::string field, std::string problem)
    : std::runtime_error(compose_input_message(file, field, problem)),
      file_(std::move(file)),
      field_(std::move(field)),
      problem_(std::move(problem)) {}

NumericalError::NumericalError(std::string diagnosis, std::string state)
    : std::runtime_error(state.empty() ? diagnosis : diagnosis + " [" + state + "]"),
      diagnosis_(std::move(diagnosis)),
      state_(std::move(state)) {}

void require_finite(double value, const std::string& what, const std::string& state) {
  if (!std::isfinite(value)) throw NumericalError(what + " is not finite", state);
}

}  // namespace wavetank
