#pragma once
/// @file
/// Output files that are either complete or absent: no reader (a CAD macro, a script, a rerun)
/// ever sees half a file.

#include <filesystem>
#include <string>

namespace holdfast {

/// Writes `bytes` to a temporary name in the same folder and renames it over `file`; a failed
/// write leaves any old file in place and no temporary behind (a full disk, a file size limit,
/// an unwritable folder). The data are synced before the rename. Throws
/// std::runtime_error("cannot write 'FILE': why"), why from errno ("No space left on device").
void WriteFileAtomically(const std::filesystem::path& file, const std::string& bytes);

}  // namespace holdfast
