#include "io/input_file.h"

#include <cerrno>
#include <cstring>
#include <fstream>

#include "holdfast/io/input_error.h"

namespace holdfast {

std::string ReadInputFile(const std::filesystem::path& path, std::uintmax_t max_bytes) {
  const std::string source = path.string();
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec) {
    throw InputError(source, "", "cannot read file: " + ec.message());
  }
  if (!std::filesystem::exists(status)) {
    throw InputError(source, "", "cannot read file: no such file");
  }
  if (std::filesystem::is_directory(status)) {
    throw InputError(source, "", "cannot read file: is a directory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError(source, "", std::string("cannot read file: ") + std::strerror(errno));
  }
  std::string text;
  char buf[1 << 16];
  while (in) {
    in.read(buf, sizeof buf);
    text.append(buf, static_cast<std::size_t>(in.gcount()));
    if (text.size() > max_bytes) {
      throw InputError(source, "",
                       "cannot read file: larger than " + std::to_string(max_bytes >> 20) + " MiB");
    }
  }
  if (in.bad()) {
    throw InputError(source, "", std::string("cannot read file: ") + std::strerror(errno));
  }
  return text;
}

}  // namespace holdfast
