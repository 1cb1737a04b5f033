#pragma once
/// @file
/// Reading an input file whole, with the errors of docs/outputs.md ("FILE: cannot read file: ...").

#include <cstdint>
#include <filesystem>
#include <string>

namespace holdfast {

/// The file's bytes. Throws InputError with an empty field for a missing file, a directory, a
/// read error or a file larger than `max_bytes` (read in chunks: a pipe or a device has no size).
std::string ReadInputFile(const std::filesystem::path& path,
                          std::uintmax_t max_bytes = std::uintmax_t{64} << 20);

}  // namespace holdfast
