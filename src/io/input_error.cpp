#include "holdfast/io/input_error.h"

namespace holdfast {
namespace {
std::string Compose(const std::string& file, const std::string& field, const std::string& problem) {
  std::string s = file;
  if (!field.empty()) {
    s += ": field '" + field + "'";
  }
  s += ": " + problem;
  // One line, always.
  for (char& c : s) {
    if (c == '\n' || c == '\r') {
      c = ' ';
    }
  }
  return s;
}
}  // namespace

InputError::InputError(std::string file, std::string field, std::string problem)
    : std::runtime_error(Compose(file, field, problem)),
      file_(std::move(file)),
      field_(std::move(field)),
      problem_(std::move(problem)) {}

}  // namespace holdfast
