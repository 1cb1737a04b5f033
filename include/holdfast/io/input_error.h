#pragma once
/// @file
/// Bad input: the one-line error of docs/outputs.md (exit 2) naming the file, the field and what is
/// wrong.

#include <stdexcept>
#include <string>

namespace holdfast {

class InputError : public std::runtime_error {
 public:
  /// `field` is a JSON path such as "cups[1].diameter" (empty when the whole file is at fault).
  InputError(std::string file, std::string field, std::string problem);
  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] const std::string& field() const { return field_; }
  [[nodiscard]] const std::string& problem() const { return problem_; }

 private:
  std::string file_, field_, problem_;
};

}  // namespace holdfast
