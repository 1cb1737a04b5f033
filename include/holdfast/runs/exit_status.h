#pragma once
/// @file
/// The exit status of a run (docs/command_line.md "Exit status").

namespace holdfast {

enum class ExitStatus {
  kHolds = 0,        ///< the design holds
  kDoesNotHold = 1,  ///< it does not (or no layout was found); the report is still written
  kBadInput = 2,     ///< bad input: one line on stderr names the file, the field and the problem
  kFailure = 3,      ///< an internal or solver failure
};

/// The process exit code of `s`.
constexpr int ToExitCode(ExitStatus s) { return static_cast<int>(s); }

}  // namespace holdfast
