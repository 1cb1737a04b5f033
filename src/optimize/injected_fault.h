#pragma once
// Faults injected into the layout solvers' callbacks, to test the failure paths (internal: a
// test hook, not part of the library's interface). The rows come back NaN, or the callback
// throws. A test sets one with ScopedFault; the command line's tests set the environment
// variable HOLDFAST_INJECT_FAULT to one of `nan`, `throw`, `nan-nlopt`, `nan-ipopt`.

#include <optional>
#include <string_view>
#include <vector>

#include "holdfast/optimize/layout_optimizer.h"

namespace holdfast::internal {

struct InjectedFault {
  enum class Kind { kNone, kNanRows, kThrow };
  Kind kind = Kind::kNone;
  bool only_solver = false;  ///< hit only `solver`; else both
  LayoutSolver solver = LayoutSolver::kNlopt;
  std::vector<int> starts;  ///< the starts it hits (OptimizeLayout); empty: all
  /// The kind that start `start` of solver `s` gets (kNone when the fault misses it).
  [[nodiscard]] Kind For(LayoutSolver s, int start) const;
};

/// The fault of a HOLDFAST_INJECT_FAULT word; throws std::invalid_argument for another word.
InjectedFault FaultFromWord(std::string_view word);

/// The fault in force: the innermost ScopedFault's, else HOLDFAST_INJECT_FAULT's, else none.
InjectedFault ActiveFault();

/// Puts `fault` in force for its lifetime (not thread-safe against solves already running).
class ScopedFault {
 public:
  explicit ScopedFault(InjectedFault fault);
  ~ScopedFault();
  ScopedFault(const ScopedFault&) = delete;
  ScopedFault& operator=(const ScopedFault&) = delete;

 private:
  std::optional<InjectedFault> previous_;
};

}  // namespace holdfast::internal
