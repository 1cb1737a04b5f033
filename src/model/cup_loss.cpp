#include "holdfast/model/cup_loss.h"

#include <algorithm>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <tuple>

#include "holdfast/model/gripper.h"

namespace holdfast {

std::vector<CupLoss> CupLosses(const std::vector<Cup>& cups) {
  std::vector<CupLoss> losses;
  std::map<std::string, std::size_t> circuit_loss;  // circuit name -> its entry in `losses`
  for (std::size_t i = 0; i < cups.size(); ++i) {
    const int index = static_cast<int>(i);
    const std::string& circuit = cups[i].circuit;
    if (circuit.empty()) {
      std::string name = "cup " + std::to_string(i);
      if (!cups[i].name.empty()) {
        name += " '" + cups[i].name + "'";
      }
      losses.push_back({{index}, std::move(name)});
    } else if (const auto it = circuit_loss.find(circuit); it != circuit_loss.end()) {
      losses[it->second].lost.push_back(index);
    } else {
      circuit_loss[circuit] = losses.size();
      losses.push_back({{index}, {}});
    }
  }
  for (const auto& [circuit, k] : circuit_loss) {
    std::string& name = losses[k].name;
    const std::vector<int>& lost = losses[k].lost;
    name = "circuit '" + circuit + "' (cup" + (lost.size() > 1 ? "s " : " ");
    for (std::size_t j = 0; j < lost.size(); ++j) {
      name += (j > 0 ? ", " : "") + std::to_string(lost[j]);
    }
    name += ")";
  }
  return losses;
}

std::vector<Cup> RemainingCups(const std::vector<Cup>& cups, const CupLoss& loss) {
  std::vector<Cup> left;
  for (std::size_t i = 0; i < cups.size(); ++i) {
    if (!std::binary_search(loss.lost.begin(), loss.lost.end(), static_cast<int>(i))) {
      left.push_back(cups[i]);
    }
  }
  return left;
}

bool LossResult::holds() const {
  return !degenerate &&
         std::all_of(results.begin(), results.end(), [](const CaseResult& r) { return r.holds(); });
}

bool LossResult::solved() const {
  return std::all_of(results.begin(), results.end(),
                     [](const CaseResult& r) { return r.solved(); });
}

std::vector<LossResult> EvaluateLosses(const std::vector<Cup>& cups, double p_atm,
                                       const std::vector<LoadCase>& loads, const HoldCriteria& hold,
                                       const EvaluateOptions& options) {
  std::vector<LossResult> out;
  for (CupLoss& loss : CupLosses(cups)) {
    LossResult r;
    r.loss = std::move(loss);
    std::vector<Cup> left = RemainingCups(cups, r.loss);
    if (left.empty()) {
      r.degenerate = true;
      r.message = "no cup is left";
      out.push_back(std::move(r));
      continue;
    }
    try {
      const Gripper gripper(std::move(left), p_atm);
      r.results = EvaluateCases(gripper, loads, hold, options);
      r.worst = FindWorst(r.results);
    } catch (const DegenerateLips& e) {
      r.degenerate = true;
      r.message = std::string("the cups left determine no pressure: ") + e.what();
    }
    out.push_back(std::move(r));
  }
  return out;
}

double LossVacuumRequired(const std::vector<LossResult>& losses) {
  double most = -std::numeric_limits<double>::infinity();
  for (const LossResult& l : losses) {
    if (l.degenerate || !l.solved() || !l.worst.common_level()) {
      return std::numeric_limits<double>::infinity();
    }
    most = std::max(most, l.worst.vl_required);
  }
  return most;
}

int WorstLoss(const std::vector<LossResult>& losses) {
  // (degenerate, no common level, vl_required), largest first; ties to the first loss.
  auto key = [](const LossResult& l) {
    return std::make_tuple(l.degenerate, !l.degenerate && !l.worst.common_level(),
                           l.degenerate ? 0.0 : l.worst.vl_required);
  };
  int worst = -1;
  for (std::size_t i = 0; i < losses.size(); ++i) {
    if (worst < 0 || key(losses[i]) > key(losses[worst])) {
      worst = static_cast<int>(i);
    }
  }
  return worst;
}

}  // namespace holdfast
