// The holdfast command line (docs/outputs.md): analyze, sweep, catalog, optimize, batch.
//
// Exit status: 0 the design holds; 1 it does not (the report is still written); 2 bad input,
// one line on stderr naming the file, the field and the problem; 3 internal or solver failure.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "holdfast/runs/batch.h"
#include "holdfast/io/catalog.h"
#include "holdfast/io/gripper_picture.h"
#include "holdfast/io/instance.h"
#include "holdfast/io/layout_output.h"
#include "holdfast/runs/part_run.h"
#include "holdfast/io/report_table.h"
#include "holdfast/io/result_json.h"
#include "holdfast/io/sweep_output.h"
#include "holdfast/io/verdict.h"
#include "holdfast/model/evaluate.h"
#include "holdfast/model/gripper.h"
#include "holdfast/optimize/layout_run.h"

namespace {

constexpr int kExitHolds = 0;
constexpr int kExitDoesNotHold = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitFailure = 3;

// Every load case of the instance evaluated on `threads` threads, with the sizing rules.
struct Analysis {
  holdfast::Gripper gripper;
  std::vector<holdfast::CaseResult> results;
  holdfast::SizingComparison rules;
};

// The instance's gripper; lips that determine no pressure are bad input (field `cups`).
holdfast::Gripper MakeGripper(const holdfast::Instance& inst) {
  try {
    return holdfast::Gripper(inst.cups, inst.p_atm);
  } catch (const holdfast::DegenerateLips& e) {
    throw holdfast::InputError(inst.source, "cups", e.what());
  }
}

Analysis Evaluate(const holdfast::Instance& inst, int threads) {
  Analysis a{MakeGripper(inst), {}, {}};
  holdfast::EvaluateOptions options;
  options.threads = threads;
  a.results = holdfast::EvaluateCases(a.gripper, inst.loads, inst.hold, options);
  a.rules = holdfast::CompareSizingRules(a.gripper, inst.loads, a.results, inst.hold, options);
  return a;
}

// The gripper with its lip pressure in the case that needs the most vacuum (Fig. 16).
void WritePicture(const holdfast::Instance& inst, const Analysis& a,
                  const std::filesystem::path& file) {
  const holdfast::WorstCase w = holdfast::FindWorst(a.results);
  for (const auto& r : a.results) {
    if (r.name != w.vl_required_case) continue;
    std::optional<Eigen::Vector3d> com;
    if (inst.has_part) com = inst.part.com;
    try {
      holdfast::WriteGripperPicture(file, a.gripper, r, inst.hold.vacuum_level, com);
    } catch (const std::runtime_error& e) {
      throw holdfast::InputError(file.string(), "--picture", e.what());
    } catch (const std::invalid_argument& e) {
      throw holdfast::InputError(file.string(), "--picture", e.what());
    }
    return;
  }
}

// 3 when some K solve failed, else 1 when some case does not hold or, with `check_face`, the
// instance's cups do not lie on its face (the reason, one sentence, on `why`), else 0.
int Verdict(const holdfast::Instance& inst, const std::vector<holdfast::CaseResult>& results,
            std::ostream& why, bool check_face = true) {
  bool holds = true;
  for (const auto& r : results) {
    if (!r.solved()) {
      std::cerr << "holdfast: error: load case '" << r.name << "': " << r.failure() << "\n";
      return kExitFailure;
    }
    holds = holds && r.holds();
  }
  // Cups given with a face must lie on it, apart: a cup off the part holds nothing.
  std::string off_face;
  if (check_face && inst.face) {
    const holdfast::LayoutCheck on_face = holdfast::CheckLayout(*inst.face, inst.cups, 0.0, 0.0);
    if (!on_face.feasible) {
      off_face = "the cups do not fit on part.face: " + on_face.violations.front();
      if (on_face.violations.size() > 1)
        off_face += " (and " + std::to_string(on_face.violations.size() - 1) + " more)";
    }
  }
  if (holds && off_face.empty()) return kExitHolds;
  why << "does not hold: ";
  if (off_face.empty())
    why << holdfast::DoesNotHoldReason(results, inst.hold, inst.vacuum_max);
  else if (holds)
    why << "every load case holds, but " << off_face;
  else
    why << off_face << "; and " << holdfast::DoesNotHoldReason(results, inst.hold, inst.vacuum_max);
  why << "\n";
  return kExitDoesNotHold;
}

void PrintWarnings(const holdfast::Instance& inst) {
  for (const auto& w : inst.warnings) std::cerr << "holdfast: warning: " << w << "\n";
}

holdfast::Instance LoadWithCups(const std::string& file) {
  holdfast::Instance inst = holdfast::LoadInstance(file);
  if (inst.cups.empty()) throw holdfast::InputError(file, "cups", "no cups to evaluate");
  if (inst.loads.empty()) throw holdfast::InputError(file, "loads", "no load cases");
  return inst;
}

int RunAnalyze(const std::string& file, bool json, int threads, const std::string& picture,
               bool per_cup) {
  const holdfast::Instance inst = LoadWithCups(file);
  PrintWarnings(inst);
  const Analysis a = Evaluate(inst, threads);
  if (!picture.empty()) WritePicture(inst, a, picture);
  if (json) {
    std::cout << holdfast::AnalysisToJson(inst, a.results, &a.rules) << "\n";
    // stdout holds exactly the document: the reason goes to stderr.
    std::ostringstream why;
    const int verdict = Verdict(inst, a.results, why);
    if (!why.str().empty()) std::cerr << "holdfast: " << why.str();
    return verdict;
  }
  std::cout << holdfast::AnalysisTable(inst, a.results, &a.rules, per_cup);
  return Verdict(inst, a.results, std::cout);
}

int RunSweep(const std::string& file, const std::string& out_dir, int threads) {
  const holdfast::Instance inst = LoadWithCups(file);
  PrintWarnings(inst);
  const Analysis a = Evaluate(inst, threads);
  const auto& results = a.results;
  std::vector<std::filesystem::path> written;
  try {
    written = holdfast::WriteSweep(inst, results, out_dir);
  } catch (const std::runtime_error& e) {
    throw holdfast::InputError(out_dir, "--out", e.what());
  }
  for (const char* ext : {".svg", ".png"}) {
    const std::filesystem::path pic = std::filesystem::path(out_dir) / (std::string("gripper") + ext);
    WritePicture(inst, a, pic);
    written.push_back(pic);
  }
  std::cout << holdfast::AnalysisTable(inst, results, &a.rules);
  for (const auto& p : written) std::cout << "wrote " << p.string() << "\n";
  return Verdict(inst, results, std::cout);
}

// The enum options' words, for CLI11's transformers (the value is the enum itself).
const std::map<std::string, holdfast::LayoutObjective> kObjectives = {
    {"detach", holdfast::LayoutObjective::kDetach},
    {"slip", holdfast::LayoutObjective::kSlip},
    {"hold", holdfast::LayoutObjective::kHold}};
const std::map<std::string, holdfast::LayoutSolver> kSolvers = {
    {"nlopt", holdfast::LayoutSolver::kNlopt}, {"ipopt", holdfast::LayoutSolver::kIpopt}};

// An enum option: one of the words of `names` (CLI11's transformer turns it into the enum's
// number, which CLI11 then reads into the enum); anything else, the enum's numbers too, is a
// parse error naming the words.
template <class E>
void EnumWords(CLI::Option* option, const std::map<std::string, E>& names) {
  std::string words;
  for (const auto& [word, value] : names) words += (words.empty() ? "" : ", ") + word;
  option->transform(CLI::Validator(
      [names, words](std::string& in) -> std::string {
        const auto it = names.find(in);
        if (it == names.end()) return "'" + in + "' is not one of " + words;
        in = std::to_string(static_cast<int>(it->second));
        return {};
      },
      words));
}

struct OptimizeArgs {
  std::string file, out, cups;
  std::optional<holdfast::LayoutObjective> objective;  // empty: optimize.objective
  holdfast::LayoutSolver solver = holdfast::LayoutSolver::kNlopt;
  int threads = 1;
  unsigned long seed = 1;
  int starts = 16;
  int global = 0;
  std::string fault;  // hidden: nan | throw | nan-nlopt | nan-ipopt (tests of the failure paths)
};

// The exit status of a part's verdict (docs/outputs.md).
int PartExit(holdfast::PartStatus s) {
  switch (s) {
    case holdfast::PartStatus::kHolds:
      return kExitHolds;
    case holdfast::PartStatus::kDoesNotHold:
    case holdfast::PartStatus::kNoLayout:
      return kExitDoesNotHold;
    case holdfast::PartStatus::kBadInput:
      return kExitBadInput;
    case holdfast::PartStatus::kFailed:
      break;
  }
  return kExitFailure;
}

int RunOptimize(const OptimizeArgs& args) {
  const holdfast::Instance inst = holdfast::LoadInstance(args.file);
  PrintWarnings(inst);
  using holdfast::InputError;
  holdfast::PartRunOptions opt;
  opt.objective = args.objective;
  opt.optimize.solver = args.solver;
  holdfast::CheckOptimizable(inst, opt.objective);
  if (!args.cups.empty()) {
    std::string why;
    if (!holdfast::ParseCupCount(args.cups, &opt.count_min, &opt.count_max, &why))
      throw InputError("command line", "--cups", why);
  }
  opt.optimize.threads = args.threads;
  opt.optimize.seed = args.seed;
  opt.optimize.starts = args.starts;
  opt.optimize.global_evaluations = args.global;
  if (!args.fault.empty()) {
    using Kind = holdfast::InjectedFault::Kind;
    holdfast::InjectedFault& f = opt.optimize.fault;
    f.kind = args.fault == "throw" ? Kind::kThrow : Kind::kNanRows;
    if (args.fault == "nan-nlopt" || args.fault == "nan-ipopt") {
      f.only_solver = true;
      f.solver = args.fault == "nan-nlopt" ? holdfast::LayoutSolver::kNlopt
                                           : holdfast::LayoutSolver::kIpopt;
    } else if (args.fault != "nan" && args.fault != "throw") {
      throw InputError("command line", "--inject-fault", "expected nan, throw, nan-nlopt or nan-ipopt");
    }
  }
  holdfast::PartRun part;
  try {
    opt.no_room_is_bad_input = true;
    part = holdfast::OptimizePart(inst, opt, args.out);
  } catch (const InputError&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw InputError(args.out, "--out", e.what());
  }
  for (const auto& p : part.written) std::cout << "wrote " << p.string() << "\n";
  if (!part.run.ok() && part.design.solver_failed) {
    std::cerr << "holdfast: " << part.message << "\n";
    return kExitFailure;
  }
  if (part.status == holdfast::PartStatus::kNoLayout || part.design.tried.size() > 1) {
    // No layout, or several types or counts: the design's sentence says it.
    std::cout << (part.design.tried.size() > 1 && part.run.ok() ? part.design.message : part.message)
              << "\n";
    return PartExit(part.status);
  }
  const holdfast::WorstCase& w = *part.worst;
  std::cout << "layout of " << part.run.cups.size() << " cups (" << part.run.message
            << "): objective " << part.run.value.objective << "; vacuum needed "
            << 100 * w.vl_required << " % (" << w.governs << ", " << w.vl_required_case << ")";
  if (std::isfinite(w.vl_upper))
    std::cout << ", most vacuum that holds " << 100 * w.vl_upper << " % (" << w.governs_upper
              << ", " << w.vl_upper_case << ")";
  std::cout << "\n";
  if (part.status == holdfast::PartStatus::kFailed) {
    std::cerr << "holdfast: error: " << part.message << "\n";
    return PartExit(part.status);
  }
  // The designer's sentence when it does not hold (the layout was checked with margin and gap).
  return Verdict(inst, part.results, std::cout, /*check_face=*/false);
}

struct BatchArgs {
  holdfast::BatchOptions options;
  std::optional<holdfast::LayoutObjective> objective;  // empty: optimize.objective
  holdfast::LayoutSolver solver = holdfast::LayoutSolver::kNlopt;
  std::string progress = "auto", cups;
  std::vector<std::string> scales;
};

// 3 when some part failed, else 2 when some part's file is bad, else 1 when some part does not
// hold (or has no layout), else 0.
int BatchExit(const holdfast::BatchResult& r) {
  using holdfast::PartStatus;
  if (r.Count(PartStatus::kFailed) > 0) return kExitFailure;
  if (r.Count(PartStatus::kBadInput) > 0) return kExitBadInput;
  if (r.Count(PartStatus::kDoesNotHold) + r.Count(PartStatus::kNoLayout) > 0) return kExitDoesNotHold;
  return kExitHolds;
}

int RunBatchCommand(BatchArgs& args) {
  using holdfast::InputError;
  holdfast::BatchOptions& o = args.options;
  o.part.objective = args.objective;
  o.part.optimize.solver = args.solver;
  if (!args.cups.empty()) {
    std::string why;
    if (!holdfast::ParseCupCount(args.cups, &o.part.count_min, &o.part.count_max, &why))
      throw InputError("command line", "--cups", why);
  }
  for (const std::string& s : args.scales) {
    const auto eq = s.find('=');
    holdfast::FolderScale fs;
    try {
      if (eq == std::string::npos || eq == 0) throw std::invalid_argument("no FOLDER=");
      fs.folder = s.substr(0, eq);
      std::size_t used = 0;
      fs.scale = std::stod(s.substr(eq + 1), &used);
      if (used != s.size() - eq - 1) throw std::invalid_argument("trailing text");
    } catch (const std::exception&) {
      throw InputError("command line", "--scale", "expected FOLDER=METRES_PER_UNIT (e.g. DAGLI=0.01), got '" + s + "'");
    }
    o.scales.push_back(fs);
  }
  using P = holdfast::BatchOptions::Progress;
  if (args.progress == "auto") {
    o.progress = P::kAuto;
  } else if (args.progress == "bar") {
    o.progress = P::kBar;
  } else if (args.progress == "lines") {
    o.progress = P::kLines;
  } else if (args.progress == "none") {
    o.progress = P::kNone;
  } else {
    throw InputError("command line", "--progress", "unknown '" + args.progress + "' (valid: auto, bar, lines, none)");
  }
  const holdfast::BatchResult r = holdfast::RunBatch(o, std::cerr);
  for (const auto& row : r.rows)
    if (row.status == holdfast::PartStatus::kBadInput)
      std::cerr << "holdfast: error: " << row.message << "\n";
  std::cout << r.rows.size() << " parts (" << r.resumed << " finished before, " << r.computed
            << " run now): " << r.Count(holdfast::PartStatus::kHolds) << " hold, "
            << r.Count(holdfast::PartStatus::kDoesNotHold) << " do not hold, "
            << r.Count(holdfast::PartStatus::kNoLayout) << " without a layout, "
            << r.Count(holdfast::PartStatus::kBadInput) << " bad input, "
            << r.Count(holdfast::PartStatus::kFailed) << " failed\n";
  for (const auto& p : r.written) std::cout << "wrote " << p.string() << "\n";
  return BatchExit(r);
}

int RunCatalog(const std::string& file, bool json) {
  const holdfast::Catalog loaded = file.empty() ? holdfast::Catalog{} : holdfast::LoadCatalog(file);
  const holdfast::Catalog& catalog = file.empty() ? holdfast::BuiltinCatalog() : loaded;
  std::cout << (json ? holdfast::CatalogJson(catalog) + "\n" : holdfast::CatalogTable(catalog));
  return kExitHolds;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"holdfast: vacuum gripper contact model (Mantriota 2007) and cup layout design"};
  app.set_version_flag("--version", std::string("holdfast ") + HOLDFAST_VERSION);
  app.require_subcommand(1);

  std::string analyze_file;
  bool analyze_json = false;
  auto* analyze = app.add_subcommand("analyze", "Evaluate the cups of FILE for every load case");
  analyze->add_option("FILE", analyze_file, "Instance file (JSON)")->required();
  analyze->add_flag("--json", analyze_json, "Print exactly one JSON document");
  std::string analyze_picture;
  analyze->add_option("--picture", analyze_picture,
                      "Also draw the gripper with its lip pressure in the worst case (.svg or .png)");
  bool analyze_per_cup = false;
  analyze->add_flag("--per-cup", analyze_per_cup,
                    "Print each cup's vacuum force, line load and lowest pressure for every case");
  int threads = 1;
  analyze->add_option("--threads", threads, "Threads over the load cases (results do not depend on it)")
      ->check(CLI::Range(1, 1024));

  std::string sweep_file, sweep_out;
  auto* sweep = app.add_subcommand("sweep", "vl_min, f_min, p0, corner pressures and K against the sweep parameter");
  sweep->add_option("FILE", sweep_file, "Instance file (JSON)")->required();
  sweep->add_option("--out", sweep_out, "Output folder for sweep.csv and the plots")->required();
  sweep->add_option("--threads", threads, "Threads over the load cases (results do not depend on it)")
      ->check(CLI::Range(1, 1024));

  std::string catalog_file;
  bool catalog_json = false;
  auto* catalog = app.add_subcommand("catalog", "List the cup catalogue (instances/catalog/cups.json)");
  catalog->add_option("--file", catalog_file, "Another catalogue file to list and check");
  catalog->add_flag("--json", catalog_json, "Print exactly one JSON document");

  OptimizeArgs oa;
  auto* optimize = app.add_subcommand("optimize", "Place the cups on the part's face (layout.json, layout.svg, report.md)");
  optimize->add_option("FILE", oa.file, "Instance file (JSON) with part.face and optimize.cup")->required();
  optimize->add_option("--out", oa.out, "Output folder")->required();
  EnumWords(optimize->add_option("--objective", oa.objective, "detach, slip or hold (default: optimize.objective)"), kObjectives);
  optimize->add_option("--cups", oa.cups, "Number of cups (default: optimize.count)");
  optimize->add_option("--threads", oa.threads, "Threads across starts")->check(CLI::Range(1, 1024));
  optimize->add_option("--seed", oa.seed, "Seed of the multistart");
  optimize->add_option("--starts", oa.starts, "Packings of the whole face the global search starts from (default 16)")->check(CLI::Range(1, 10000));
  optimize->add_option("--global", oa.global,
                       "Evaluations of a global phase (NLopt ISRES) before the local starts (default 0: none)")
      ->check(CLI::Range(0, 10000000));
  optimize->add_option("--inject-fault", oa.fault, "")->group("");  // tests only
  EnumWords(optimize->add_option("--solver", oa.solver, "nlopt (SLSQP, default) or ipopt"), kSolvers);

  BatchArgs ba;
  ba.options.part.optimize.starts = 16;
  auto* batch = app.add_subcommand("batch", "Optimise every part of a folder (*.json instances, *.dxf faces); resumable");
  batch->add_option("DIR", ba.options.dir, "Folder of parts (searched recursively)")->required();
  batch->add_option("--out", ba.options.out, "Output folder: one folder per part, summary.csv, summary.md")->required();
  batch->add_option("--defaults", ba.options.defaults, "Defaults file: an instance without a face (instances/defaults/)");
  batch->add_option("--threads", ba.options.threads, "Parts solved at once")->check(CLI::Range(1, 1024));
  batch->add_option("--scale", ba.scales, "FOLDER=M: DXF faces under a folder FOLDER are in M metres per unit (repeatable)");
  batch->add_option("--ignore-layer", ba.options.ignored_layer_prefixes,
                    "PREFIX: entities on DXF layers whose name starts with it are not read (repeatable; e.g. zone_)");
  EnumWords(batch->add_option("--objective", ba.objective, "detach, slip or hold (default: optimize.objective)"), kObjectives);
  batch->add_option("--cups", ba.cups, "Number of cups N or MIN..MAX (default: optimize.count)");
  batch->add_option("--starts", ba.options.part.optimize.starts, "Packings of each face the global search starts from (default 16)")->check(CLI::Range(1, 10000));
  batch->add_option("--seed", ba.options.part.optimize.seed, "Seed of the multistart");
  batch->add_option("--global", ba.options.part.optimize.global_evaluations,
                    "Evaluations of a global phase (NLopt ISRES) per part before its local starts (default 0: none)")
      ->check(CLI::Range(0, 10000000));
  EnumWords(batch->add_option("--solver", ba.solver, "nlopt (SLSQP, default) or ipopt"), kSolvers);
  batch->add_option("--progress", ba.progress, "auto (a bar on a terminal, else lines), bar, lines or none");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string msg = e.what();
    for (char& c : msg)
      if (c == '\n') c = ' ';
    std::cerr << "holdfast: error: command line: " << msg << " (see holdfast --help)\n";
    return kExitBadInput;
  }

  try {
    if (*analyze) return RunAnalyze(analyze_file, analyze_json, threads, analyze_picture, analyze_per_cup);
    if (*sweep) return RunSweep(sweep_file, sweep_out, threads);
    if (*catalog) return RunCatalog(catalog_file, catalog_json);
    if (*optimize) return RunOptimize(oa);
    if (*batch) return RunBatchCommand(ba);
  } catch (const holdfast::InputError& e) {
    std::cerr << "holdfast: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "holdfast: internal error: " << e.what() << "\n";
    return kExitFailure;
  }
  return kExitFailure;
}
