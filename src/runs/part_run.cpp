#include "holdfast/runs/part_run.h"

#include <algorithm>
#include <array>
#include <stdexcept>
#include <utility>

#include "holdfast/io/input_error.h"
#include "holdfast/io/layout_output.h"
#include "holdfast/io/verdict.h"
#include "holdfast/model/gripper.h"
#include "text/enum_names.h"
#include "text/number_text.h"

namespace holdfast {
namespace {

constexpr std::array<text::EnumName<PartStatus>, 5> kStatusNames{{
    {PartStatus::kHolds, "holds"},
    {PartStatus::kDoesNotHold, "does_not_hold"},
    {PartStatus::kNoLayout, "no_layout"},
    {PartStatus::kBadInput, "bad_input"},
    {PartStatus::kFailed, "failed"},
}};

}  // namespace

std::string_view ToString(PartStatus s) { return text::NameOf(kStatusNames, s); }

PartStatus PartStatusFromString(std::string_view s) {
  return text::ValueOf(kStatusNames, s, "part status");
}

bool PartRunOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why) {
      *why = m;
    }
    return false;
  };
  if ((count_min != 0 || count_max != 0) &&
      !(count_min >= 1 && count_min <= count_max && count_max <= 64)) {
    return fail("count: must be 1 <= count_min <= count_max <= 64");
  }
  return optimize.IsValid(why);
}

void CheckOptimizable(const Instance& inst, std::optional<LayoutObjective> objective) {
  const std::string& file = inst.source;
  if (!inst.face) {
    throw InputError(file, "part.face", "is required to place cups");
  }
  if (!inst.optimize || !inst.optimize->cup) {
    throw InputError(file, "optimize.cup", "is required: the cup to place");
  }
  if (inst.loads.empty()) {
    throw InputError(file, "loads", "no load cases");
  }
  if (!inst.has_part) {
    throw InputError(file, "part.com",
                     "is required to place cups (or part.areal_density and part.thickness)");
  }
  const LayoutObjective o = objective.value_or(inst.optimize->objective);
  if (o != LayoutObjective::kDetach && !inst.hold.friction) {
    throw InputError(file, "part.friction",
                     "is required for the '" + std::string(ToString(o)) + "' objective");
  }
}

PartRun OptimizePart(const Instance& inst, const PartRunOptions& options,
                     const std::filesystem::path& out_dir) {
  std::string why;
  if (!options.IsValid(&why)) {
    throw InputError("command line", "", why);
  }
  CheckOptimizable(inst, options.objective);
  LayoutRunOptions opt;
  opt.margin = inst.optimize->margin;
  opt.gap = inst.optimize->gap;
  opt.objective = options.objective.value_or(inst.optimize->objective);
  opt.optimize = options.optimize;
  LayoutDesignOptions design;
  design.count_min = options.count_min > 0 ? options.count_min : inst.optimize->count;
  design.count_max = options.count_min > 0 ? options.count_max : inst.optimize->count_max;
  design.run = opt;
  design.vacuum_available = inst.vacuum_max.value_or(inst.hold.vacuum_level);
  design.angle_step = inst.optimize->angle_step;
  design.user_cups = inst.cups;
  Face face = *inst.face;
  if (!inst.optimize->envelope.empty()) {  // else the face's own (a layout drawing's ENVELOPE)
    face.envelope = inst.optimize->envelope;
  }

  PartRun part;
  part.design = DesignLayout(face, inst.optimize->types, inst.p_atm, inst.loads, inst.hold,
                             inst.part.com, design);
  const auto& tried = part.design.tried;
  if (options.no_room_is_bad_input && !tried.empty() &&
      std::all_of(tried.begin(), tried.end(),
                  [](const LayoutCandidate& c) { return c.run.region.empty(); })) {
    throw InputError(inst.source, "optimize.cup",
                     "does not fit anywhere on part.face with optimize.margin " +
                         text::Significant(1000.0 * opt.margin, 6) +
                         " mm: " + tried.front().run.region.message);
  }
  if (const LayoutCandidate* best = part.design.best()) {
    part.run = best->run;
  } else if (!tried.empty()) {
    part.run = tried.front().run;
  }
  // No layout of one type and count: say in the designer's words why nothing fits.
  if (!part.run.ok() && tried.size() == 1 && !part.design.solver_failed) {
    LayoutRunOptions one = opt;
    one.count = tried.front().count;
    part.run.message =
        NoLayoutReason(face, inst.optimize->types[tried.front().type], one, part.run);
    part.design.message = part.run.message;
  } else if (!part.run.ok()) {
    part.run.message = part.design.message;
  }
  if (!part.run.cups.empty()) {
    const Gripper gripper(part.run.cups, inst.p_atm);
    EvaluateOptions eval;
    eval.threads = options.optimize.threads;
    part.results = EvaluateCases(gripper, inst.loads, inst.hold, eval);
    part.worst = FindWorst(part.results);
    if (inst.hold.redundancy >= 1) {
      part.losses = EvaluateLosses(part.run.cups, inst.p_atm, inst.loads, inst.hold, eval);
    }
  }
  if (!out_dir.empty()) {
    Instance drawn = inst;  // the outputs draw the envelope with the face
    drawn.face->envelope = face.envelope;
    part.written = WriteLayoutOutputs(drawn, part.run, part.results, out_dir, &part.design,
                                      part.losses ? &*part.losses : nullptr);
  }

  if (!part.run.ok()) {
    // Every attempt failed in both solvers: a failure, not a finding about the part.
    part.status = part.design.solver_failed ? PartStatus::kFailed : PartStatus::kNoLayout;
    part.message =
        (part.design.solver_failed ? "solver failure: " : "no layout: ") + part.design.message;
    return part;
  }
  if (part.design.tried.size() > 1) {
    // Several types or counts: the verdict is the design question's, at the available vacuum.
    part.status = part.design.holds ? PartStatus::kHolds : PartStatus::kDoesNotHold;
    part.message = part.design.message;
    return part;
  }
  part.status = PartStatus::kHolds;
  part.message = part.run.message;
  for (const auto& r : part.results) {
    if (!r.solved()) {
      part.status = PartStatus::kFailed;
      part.message = "load case '" + r.name + "': " + r.failure();
      return part;
    }
    if (!r.holds()) {
      part.status = PartStatus::kDoesNotHold;
    }
  }
  if (part.status == PartStatus::kDoesNotHold) {
    part.message = "does not hold: " + DoesNotHoldReason(part.results, inst.hold, inst.vacuum_max);
  } else if (part.losses) {
    for (const LossResult& l : *part.losses) {
      if (!l.solved()) {
        part.status = PartStatus::kFailed;
        part.message = "with " + l.loss.name + " lost: a K solve failed";
        return part;
      }
    }
    if (const std::string why = LossReason(*part.losses, inst.hold, inst.vacuum_max);
        !why.empty()) {
      part.status = PartStatus::kDoesNotHold;
      part.message = "does not hold: every load case holds, but " + why;
    }
  }
  return part;
}

}  // namespace holdfast
