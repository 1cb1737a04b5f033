#pragma once
/// @file
/// Output files that are either complete or absent: no reader (a CAD macro, a script, a rerun)
/// ever sees half a file.

#include <filesystem>
#include <string>

namespace holdfast {

/// Writes `bytes` to a temporary name in the same folder and renames it over `file`; a failed
/// write leaves any old file in place. Throws std::runtime_error("cannot write 'FILE': why").
void WriteFileAtomically(const std::filesystem::path& file, const std::string& bytes);

}  // namespace holdfast
