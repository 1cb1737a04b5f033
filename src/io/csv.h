#pragma once
// The one CSV writer of the outputs (internal): RFC 4180 cells and rows, "\n" line ends.

#include <string>
#include <string_view>
#include <vector>

namespace holdfast::csv {

/// A cell: quoted only when it holds a separator, a quote, a carriage return or a line feed,
/// its quotes doubled.
inline std::string Cell(std::string_view s) {
  if (s.find_first_of(",\"\r\n") == std::string_view::npos) {
    return std::string(s);
  }
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"') {
      out += '"';
    }
    out += c;
  }
  out += '"';
  return out;
}

/// A row of cells already made (Cell for text, numbers as they are), ended by "\n".
inline std::string Row(const std::vector<std::string>& cells) {
  std::string out;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i > 0) {
      out += ',';
    }
    out += cells[i];
  }
  out += '\n';
  return out;
}

}  // namespace holdfast::csv
