#pragma once
// Text quoted back to the user (internal): a key, a value, a library's error text, on one
// printable line and short.

#include <cstddef>
#include <cstdio>
#include <string>
#include <string_view>

namespace holdfast::text {

/// `s` with every byte outside printable ASCII as \xNN, cut after `max_len` characters ("...").
inline std::string Printable(std::string_view s, std::size_t max_len = 160) {
  std::string out;
  for (const unsigned char c : s) {
    if (out.size() >= max_len) {
      out += "...";
      break;
    }
    if (c < 0x20 || c >= 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}

}  // namespace holdfast::text
