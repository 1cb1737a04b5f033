#pragma once
// What every parser target checks of a rejection: docs/outputs.md's one line naming the file.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "holdfast/io/input_error.h"

namespace holdfast_fuzz {

/// Aborts (a finding) unless `e`'s message is one line that starts with `source`.
inline void CheckRejection(const holdfast::InputError& e, const std::string& source) {
  const std::string m = e.what();
  if (m.find('\n') != std::string::npos || m.rfind(source, 0) != 0) {
    std::fprintf(stderr, "InputError not one line naming the file: %s\n", m.c_str());
    std::abort();
  }
}

}  // namespace holdfast_fuzz
