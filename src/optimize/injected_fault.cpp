#include "optimize/injected_fault.h"

#include <algorithm>
#include <cstdlib>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>

namespace holdfast::internal {
namespace {

std::mutex& FaultMutex() {
  static std::mutex m;
  return m;
}

std::optional<InjectedFault>& Scoped() {
  static std::optional<InjectedFault> fault;
  return fault;
}

}  // namespace

InjectedFault::Kind InjectedFault::For(LayoutSolver s, int start) const {
  if (kind == Kind::kNone || (only_solver && s != solver)) {
    return Kind::kNone;
  }
  const bool hit = starts.empty() || std::find(starts.begin(), starts.end(), start) != starts.end();
  return hit ? kind : Kind::kNone;
}

InjectedFault FaultFromWord(std::string_view word) {
  InjectedFault f;
  if (word == "nan" || word == "nan-nlopt" || word == "nan-ipopt") {
    f.kind = InjectedFault::Kind::kNanRows;
  } else if (word == "throw") {
    f.kind = InjectedFault::Kind::kThrow;
  } else {
    throw std::invalid_argument("HOLDFAST_INJECT_FAULT: '" + std::string(word) +
                                "' is not one of nan, throw, nan-nlopt, nan-ipopt");
  }
  if (word != "nan" && word != "throw") {
    f.only_solver = true;
    f.solver = word == "nan-nlopt" ? LayoutSolver::kNlopt : LayoutSolver::kIpopt;
  }
  return f;
}

InjectedFault ActiveFault() {
  {
    const std::lock_guard<std::mutex> lock(FaultMutex());
    if (Scoped()) {
      return *Scoped();
    }
  }
  const char* word = std::getenv("HOLDFAST_INJECT_FAULT");
  if (word == nullptr || *word == '\0') {
    return {};
  }
  return FaultFromWord(word);
}

ScopedFault::ScopedFault(InjectedFault fault) {
  const std::lock_guard<std::mutex> lock(FaultMutex());
  previous_ = std::exchange(Scoped(), std::move(fault));
}

ScopedFault::~ScopedFault() {
  const std::lock_guard<std::mutex> lock(FaultMutex());
  Scoped() = std::move(previous_);
}

}  // namespace holdfast::internal
