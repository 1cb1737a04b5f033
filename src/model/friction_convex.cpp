#include "model/friction_convex.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <coin/IpIpoptApplication.hpp>
#include <coin/IpTNLP.hpp>
#include <exception>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <utility>
#include <vector>

#include "holdfast/geometry/lip.h"
#include "holdfast/model/detachment.h"
#include "text/enum_names.h"

namespace holdfast {

bool ConvexFrictionOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* msg) {
    if (why) {
      *why = msg;
    }
    return false;
  };
  if (panels_per_piece < 1) {
    return fail("panels_per_piece must be at least 1");
  }
  if (order < 1 || order > 16) {
    return fail("order must be in [1, 16] (Gauss-Legendre table)");
  }
  if (!(tolerance > 0 && tolerance < 1)) {
    return fail("tolerance must be in (0, 1)");
  }
  if (max_iterations < 1) {
    return fail("max_iterations must be at least 1");
  }
  if (refine_levels < 0 || refine_levels > 3) {
    return fail("refine_levels must be in [0, 3]");
  }
  return true;
}

constexpr std::array<text::EnumName<ConvexFrictionStatus>, 4> kConvexStatusNames{{
    {ConvexFrictionStatus::kSolved, "solved"},
    {ConvexFrictionStatus::kNoTangentialLoad, "no_tangential_load"},
    {ConvexFrictionStatus::kLipsUnloaded, "lips_unloaded"},
    {ConvexFrictionStatus::kFailed, "failed"},
}};

std::string_view ToString(ConvexFrictionStatus s) { return text::NameOf(kConvexStatusNames, s); }

namespace detail {
namespace {

using Ipopt::Index;
using Ipopt::Number;

// The sampled lips of every cup, reduced to what the SOCP needs, in scaled units (see
// ConvexFrictionNlp). Samples that carry no normal load (p_j <= 0) are left out: their friction
// bound is zero.
struct SocpData {
  std::vector<double> load;          // c_j / N: share of the normal line load, p_j w_j / N
  std::vector<Eigen::Vector2d> arm;  // (P_j - C) / extent
  Eigen::Vector3d rhs;               // -(Fx, Fy, Tz_C / extent) / (N f_ref)
};

// The SOCP of friction_convex.h in variables scaled to order one:
//   x = (s, u_0, ..., u_{n-1}),  f = f_ref s,  tau_j = f_ref c_j u_j,  c_j = p_j w_j,
//   min s  s.t.  sum_j (c_j / N) u_j = -(Fx, Fy) / (N f_ref)                       (rows 0, 1)
//                sum_j (c_j / N) r_j x u_j = -Tz_C / (N extent f_ref)              (row 2)
//                |u_j|^2 - s^2 <= 0,  s >= 0                                        (rows 3 + j)
// with r_j = (P_j - C) / extent and Tz_C the load's moment about the lip centroid C. f_ref is a
// lower bound of f (the lips can resist at most f N of force and f N extent of torsion about C),
// so s >= 1 at the optimum and every row and variable is of order one whatever the units.
//
// A thin delegate in the shape of Ipopt's examples/hs071_cpp. Callbacks catch everything: an
// exception is recorded and the solver stopped from intermediate_callback.
class ConvexFrictionNlp : public Ipopt::TNLP {
 public:
  // What finalize_solution leaves behind.
  struct Outcome {
    bool finalized = false;
    ConvexFrictionStatus status = ConvexFrictionStatus::kFailed;
    std::string message;
    double s = 0.0;
    std::vector<Eigen::Vector2d> u;
    Eigen::Vector3d lambda = Eigen::Vector3d::Zero();  // multipliers of rows 0, 1, 2
    int iterations = 0;
  };

  ConvexFrictionNlp(const SocpData* data, double s_start) : data_(data), s_start_(s_start) {}

  [[nodiscard]] const Outcome& outcome() const { return outcome_; }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    const Index ns = Samples();
    n = 1 + 2 * ns;
    m = 3 + ns;
    nnz_jac_g = kJacPerSample * ns;
    nnz_h_lag = 1 + 2 * ns;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    assert(n == 1 + 2 * Samples() && m == 3 + Samples());
    (void)n;
    (void)m;
    // Ipopt reads |bound| >= 1e19 (nlp_upper_bound_inf) as no bound.
    constexpr Number kNone = 2e19;
    x_l[0] = 0.0;
    x_u[0] = kNone;
    for (Index i = 1; i < n; ++i) {
      x_l[i] = -kNone;
      x_u[i] = kNone;
    }
    for (int r = 0; r < 3; ++r) {
      g_l[r] = g_u[r] = data_->rhs(r);
    }
    for (Index j = 0; j < Samples(); ++j) {
      g_l[3 + j] = -kNone;
      g_u[3 + j] = 0.0;
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* /*z_L*/,
                          Number* /*z_U*/, Index /*m*/, bool init_lambda,
                          Number* /*lambda*/) override {
    // Only a primal start: no friction yet, every cone strictly feasible.
    if (!init_x || init_z || init_lambda) {
      return false;
    }
    x[0] = s_start_;
    for (Index i = 1; i < n; ++i) {
      x[i] = 0.0;
    }
    return true;
  }

  bool eval_f(Index /*n*/, const Number* x, bool /*new_x*/, Number& obj_value) override {
    obj_value = x[0];
    return true;
  }

  bool eval_grad_f(Index n, const Number* /*x*/, bool /*new_x*/, Number* grad_f) override {
    grad_f[0] = 1.0;
    for (Index i = 1; i < n; ++i) {
      grad_f[i] = 0.0;
    }
    return true;
  }

  bool eval_g(Index /*n*/, const Number* x, bool /*new_x*/, Index /*m*/, Number* g) override {
    return Guarded([&] {
      const double s = x[0];
      double gx = 0.0, gy = 0.0, gm = 0.0;
      for (Index j = 0; j < Samples(); ++j) {
        const double ux = x[1 + 2 * j], uy = x[2 + 2 * j];
        const double c = data_->load[j];
        const Eigen::Vector2d& r = data_->arm[j];
        gx += c * ux;
        gy += c * uy;
        gm += c * (r.x() * uy - r.y() * ux);
        g[3 + j] = ux * ux + uy * uy - s * s;
      }
      g[0] = gx;
      g[1] = gy;
      g[2] = gm;
    });
  }

  bool eval_jac_g(Index /*n*/, const Number* x, bool /*new_x*/, Index /*m*/, Index nele_jac,
                  Index* i_row, Index* j_col, Number* values) override {
    assert(nele_jac == kJacPerSample * Samples());
    (void)nele_jac;
    return Guarded([&] {
      // Per sample, in this order: row 0 and row 2 by u_x, row 1 and row 2 by u_y, then the
      // cone row by u_x, u_y and s.
      if (values == nullptr) {
        Index k = 0;
        for (Index j = 0; j < Samples(); ++j) {
          const Index ux = 1 + 2 * j, uy = 2 + 2 * j, cone = 3 + j;
          const Index rows[kJacPerSample] = {0, 2, 1, 2, cone, cone, cone};
          const Index cols[kJacPerSample] = {ux, ux, uy, uy, ux, uy, 0};
          for (int e = 0; e < kJacPerSample; ++e, ++k) {
            i_row[k] = rows[e];
            j_col[k] = cols[e];
          }
        }
        assert(k == nele_jac);
        return;
      }
      const double s = x[0];
      Index k = 0;
      for (Index j = 0; j < Samples(); ++j) {
        const double c = data_->load[j];
        const Eigen::Vector2d& r = data_->arm[j];
        values[k++] = c;           // row 0 by u_x
        values[k++] = -c * r.y();  // row 2 by u_x: d(r x u)/du_x = -r_y
        values[k++] = c;           // row 1 by u_y
        values[k++] = c * r.x();   // row 2 by u_y
        values[k++] = 2.0 * x[1 + 2 * j];
        values[k++] = 2.0 * x[2 + 2 * j];
        values[k++] = -2.0 * s;
      }
    });
  }

  // Exact Hessian of the Lagrangian: the objective and the equilibrium rows are linear, each
  // cone row contributes diag(2, 2) on its u_j and -2 on s. Lower triangle: (s, s) first, then
  // (u_jx, u_jx), (u_jy, u_jy).
  bool eval_h(Index /*n*/, const Number* /*x*/, bool /*new_x*/, Number /*obj_factor*/, Index /*m*/,
              const Number* lambda, bool /*new_lambda*/, Index nele_hess, Index* i_row,
              Index* j_col, Number* values) override {
    assert(nele_hess == 1 + 2 * Samples());
    (void)nele_hess;
    return Guarded([&] {
      if (values == nullptr) {
        i_row[0] = j_col[0] = 0;
        for (Index j = 0; j < Samples(); ++j) {
          i_row[1 + 2 * j] = j_col[1 + 2 * j] = 1 + 2 * j;
          i_row[2 + 2 * j] = j_col[2 + 2 * j] = 2 + 2 * j;
        }
        return;
      }
      double sum = 0.0;
      for (Index j = 0; j < Samples(); ++j) {
        const double l = lambda[3 + j];
        values[1 + 2 * j] = 2.0 * l;
        values[2 + 2 * j] = 2.0 * l;
        sum += l;
      }
      values[0] = -2.0 * sum;
    });
  }

  bool intermediate_callback(Ipopt::AlgorithmMode /*mode*/, Index iter, Number /*obj_value*/,
                             Number /*inf_pr*/, Number /*inf_du*/, Number /*mu*/, Number /*d_norm*/,
                             Number /*regularization_size*/, Number /*alpha_du*/,
                             Number /*alpha_pr*/, Index /*ls_trials*/,
                             const Ipopt::IpoptData* /*ip_data*/,
                             Ipopt::IpoptCalculatedQuantities* /*ip_cq*/) override {
    outcome_.iterations = iter;
    return !callback_failed_;  // false stops Ipopt (USER_REQUESTED_STOP)
  }

  // The one place where Ipopt's outcome becomes a ConvexFrictionStatus.
  void finalize_solution(Ipopt::SolverReturn status, Index /*n*/, const Number* x,
                         const Number* /*z_L*/, const Number* /*z_U*/, Index /*m*/,
                         const Number* /*g*/, const Number* lambda, Number /*obj_value*/,
                         const Ipopt::IpoptData* /*ip_data*/,
                         Ipopt::IpoptCalculatedQuantities* /*ip_cq*/) override {
    try {
      outcome_.finalized = true;
      outcome_.s = x[0];
      outcome_.u.resize(Samples());
      for (Index j = 0; j < Samples(); ++j) {
        outcome_.u[j] = {x[1 + 2 * j], x[2 + 2 * j]};
      }
      outcome_.lambda = Eigen::Vector3d(lambda[0], lambda[1], lambda[2]);
      if (status == Ipopt::SUCCESS && !callback_failed_) {
        outcome_.status = ConvexFrictionStatus::kSolved;
        outcome_.message = "SOCP solved by Ipopt";
      } else {
        // Anything short of SUCCESS (including STOP_AT_ACCEPTABLE_POINT, a looser tolerance than
        // asked for) is a failure: a check that reports an unconverged number as solved would
        // be worse than none.
        outcome_.status = ConvexFrictionStatus::kFailed;
        std::ostringstream os;
        os << "Ipopt stopped with " << SolverReturnName(status) << " after " << outcome_.iterations
           << " iterations";
        if (callback_failed_) {
          os << " (callback error: " << callback_error_ << ")";
        }
        outcome_.message = os.str();
      }
    } catch (...) {
      // Only an allocation can fail here; the result stays kFailed.
      outcome_.finalized = false;
    }
  }

 private:
  static constexpr int kJacPerSample = 7;

  [[nodiscard]] Index Samples() const { return static_cast<Index>(data_->load.size()); }

  // Run a callback body, turning any exception into a recorded error and a false return, so
  // that nothing crosses into Ipopt's C++ frames.
  template <typename Body>
  bool Guarded(Body&& body) noexcept {
    try {
      body();
      return true;
    } catch (const std::exception& e) {
      Record(e.what());
    } catch (...) {
      Record("unknown exception");
    }
    return false;
  }

  // Keeps the first error; copying its text may itself fail, the flag may not.
  void Record(const char* what) noexcept {
    callback_failed_ = true;
    try {
      if (callback_error_.empty()) {
        callback_error_ = what;
      }
    } catch (...) {
    }
  }

  static const char* SolverReturnName(Ipopt::SolverReturn s) {
    switch (s) {
      case Ipopt::SUCCESS:
        return "SUCCESS";
      case Ipopt::MAXITER_EXCEEDED:
        return "MAXITER_EXCEEDED";
      case Ipopt::CPUTIME_EXCEEDED:
        return "CPUTIME_EXCEEDED";
      case Ipopt::STOP_AT_TINY_STEP:
        return "STOP_AT_TINY_STEP";
      case Ipopt::STOP_AT_ACCEPTABLE_POINT:
        return "STOP_AT_ACCEPTABLE_POINT";
      case Ipopt::LOCAL_INFEASIBILITY:
        return "LOCAL_INFEASIBILITY";
      case Ipopt::USER_REQUESTED_STOP:
        return "USER_REQUESTED_STOP";
      case Ipopt::FEASIBLE_POINT_FOUND:
        return "FEASIBLE_POINT_FOUND";
      case Ipopt::DIVERGING_ITERATES:
        return "DIVERGING_ITERATES";
      case Ipopt::RESTORATION_FAILURE:
        return "RESTORATION_FAILURE";
      case Ipopt::ERROR_IN_STEP_COMPUTATION:
        return "ERROR_IN_STEP_COMPUTATION";
      case Ipopt::INVALID_NUMBER_DETECTED:
        return "INVALID_NUMBER_DETECTED";
      case Ipopt::TOO_FEW_DEGREES_OF_FREEDOM:
        return "TOO_FEW_DEGREES_OF_FREEDOM";
      case Ipopt::INVALID_OPTION:
        return "INVALID_OPTION";
      case Ipopt::OUT_OF_MEMORY:
        return "OUT_OF_MEMORY";
      case Ipopt::INTERNAL_ERROR:
        return "INTERNAL_ERROR";
      case Ipopt::UNASSIGNED:
        return "UNASSIGNED";
    }
    return "unknown SolverReturn";
  }

  const SocpData* data_;
  double s_start_;
  bool callback_failed_ = false;
  std::string callback_error_;
  Outcome outcome_;
};

// The lips sampled by SampleLip at successively finer levels: level l has
// panels_per_piece * kRefineFactor^l Gauss-Legendre panels on every piece (arcs: per quarter
// turn), so panel k of a piece at level l is exactly the union of its panels
// kRefineFactor k ... kRefineFactor (k + 1) - 1 at level l + 1, with the same weights.
// Refinement near K picks panels from finer levels without changing the rule elsewhere.
constexpr int kRefineFactor = 8;

class LevelSampling {
 public:
  LevelSampling(const Lip* lip, int panels_per_piece, int order)
      : lip_(lip), panels_per_piece_(panels_per_piece), order_(order) {
    // SampleLip's panel count per piece: one per piece, arcs one per started quarter turn.
    int first = 0;
    for (const LipPiece& piece : lip->pieces()) {
      int n = 1;
      if (piece.kind == LipPiece::Kind::kArc) {
        n = std::max(1, static_cast<int>(
                            std::ceil(std::abs(piece.sweep) / (0.5 * std::numbers::pi) - 1e-9)));
      }
      first_.push_back(first);
      count_.push_back(n);
      first += n;
    }
    total_ = first;
  }

  [[nodiscard]] int pieces() const { return static_cast<int>(count_.size()); }
  /// Panels of `piece` at `level`.
  [[nodiscard]] int Panels(int level, int piece) const {
    return count_[piece] * panels_per_piece_ * Factor(level);
  }
  /// The `order` samples of one panel.
  [[nodiscard]] const LipSample* Panel(int level, int piece, int index) {
    while (static_cast<int>(levels_.size()) <= level) {
      const int l = static_cast<int>(levels_.size());
      levels_.push_back(SampleLip(*lip_, panels_per_piece_ * Factor(l), order_));
      if (static_cast<long>(levels_.back().size()) !=
          static_cast<long>(total_) * panels_per_piece_ * Factor(l) * order_) {
        throw std::logic_error(
            "SampleLip's panel layout is not the one SolveFrictionConvex assumes");
      }
    }
    const long offset =
        (static_cast<long>(first_[piece]) * panels_per_piece_ * Factor(level) + index) * order_;
    return levels_[level].data() + offset;
  }

 private:
  static int Factor(int level) {
    int f = 1;
    for (int l = 0; l < level; ++l) {
      f *= kRefineFactor;
    }
    return f;
  }
  const Lip* lip_;
  int panels_per_piece_, order_;
  std::vector<int> first_, count_;  // level-0 panels: index of a piece's first, and how many
  int total_ = 0;
  std::vector<std::vector<LipSample>> levels_;
};

struct PanelId {
  int cup, piece, level, index;
};

}  // namespace
}  // namespace detail

ConvexFrictionResult SolveFrictionConvex(const Gripper& gripper, const PressureField& field,
                                         const Wrench& load, const ConvexFrictionOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) {
    throw std::invalid_argument("ConvexFrictionOptions: " + why);
  }
  ConvexFrictionResult result;
  const Eigen::Vector2d& cen = gripper.LipCentroid();
  const double ext = gripper.Extent();
  const auto& cups = gripper.cups();

  // The cone |tau| <= f p requires p >= 0 (docs/model.md "Detachment"): with a lip point lifted
  // there is no friction problem to solve. Same threshold as SolveFriction. N is exact from the
  // stiffness-weighted lip moments (eq. 17's \int p dl).
  const double n_total = gripper.TotalLineLoad(field);  // N
  if (std::string reason = LipsUnloadedReason(gripper, field); !reason.empty()) {
    result.status = ConvexFrictionStatus::kLipsUnloaded;
    result.message = std::move(reason);
    return result;
  }

  // The load about the lip centroid, in N and N m / extent: (Fx, Fy, Tz_C / extent).
  const double tz_c = load.torque.z() - (cen.x() * load.force.y() - cen.y() * load.force.x());
  const Eigen::Vector3d l_c(load.force.x(), load.force.y(), tz_c / ext);
  if (!(l_c.norm() > 1e-14 * n_total)) {
    result.status = ConvexFrictionStatus::kNoTangentialLoad;
    result.message = "no tangential load: f = 0";
    return result;
  }
  // |sum tau| <= f N and |sum (P - C) x tau| <= f N extent, so f >= f_ref.
  const double f_ref = std::max(l_c.head<2>().norm(), std::abs(l_c.z())) / n_total;

  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  auto& opts = *app->Options();
  opts.SetIntegerValue("print_level", 0);
  opts.SetStringValue("sb", "yes");
  opts.SetNumericValue("tol", options.tolerance);
  opts.SetIntegerValue("max_iter", options.max_iterations);
  opts.SetStringValue("hessian_approximation", "exact");
  // The equilibrium rows are linear: their Jacobian is evaluated once.
  opts.SetStringValue("jac_c_constant", "yes");
  // The KKT matrix has four dense rows (s and the three equilibrium rows touch every sample).
  // QAMD detects them and orders them last, so the factor stays O(n); MUMPS's automatic choice
  // switches to another ordering above a few thousand samples and then fills in densely (a
  // 2560-sample square took 266 s instead of 0.6 s).
  opts.SetStringValue("linear_solver", "mumps");
  opts.SetIntegerValue("mumps_pivot_order", 6);
  // "" skips reading an ipopt.opt from the working directory: the check must not depend on it.
  const Ipopt::ApplicationReturnStatus init = app->Initialize("");
  if (init != Ipopt::Solve_Succeeded) {
    result.message = "Ipopt did not initialise (ApplicationReturnStatus " +
                     std::to_string(static_cast<int>(init)) + ")";
    return result;  // kFailed
  }

  std::vector<detail::LevelSampling> sampling;
  std::vector<detail::PanelId> panels;
  for (int c = 0; c < static_cast<int>(cups.size()); ++c) {
    sampling.emplace_back(&cups[c].lip, options.panels_per_piece, options.order);
    for (int i = 0; i < sampling[c].pieces(); ++i) {
      for (int k = 0; k < sampling[c].Panels(0, i); ++k) {
        panels.push_back({c, i, 0, k});
      }
    }
  }

  for (int round = 0;; ++round) {
    detail::SocpData data;
    std::vector<Eigen::Vector2d> points;  // P_j, m, kept for the twist's sign
    std::vector<double> line_load;        // c_j = p_j w_j, N
    for (const detail::PanelId& id : panels) {
      const LipSample* s = sampling[id.cup].Panel(id.level, id.piece, id.index);
      for (int i = 0; i < options.order; ++i) {
        const double c = field.At(s[i].point, cups[id.cup].stiffness) * s[i].weight;
        if (!(c > 0.0)) {
          continue;  // no normal load, no friction: tau_j = 0
        }
        points.push_back(s[i].point);
        line_load.push_back(c);
        data.load.push_back(c / n_total);
        data.arm.push_back((s[i].point - cen) / ext);
      }
    }
    data.rhs = -l_c / (n_total * f_ref);

    // s = 2 is strictly inside every cone at u = 0 and within a small factor of the optimum.
    // The SmartPtr owns the adapter; `adapter` only reads its outcome while `nlp` is alive.
    auto* adapter = new detail::ConvexFrictionNlp(&data, 2.0);
    Ipopt::SmartPtr<Ipopt::TNLP> nlp = adapter;
    const Ipopt::ApplicationReturnStatus app_status = app->OptimizeTNLP(nlp);
    const auto& outcome = adapter->outcome();
    result.iterations += outcome.iterations;
    if (!outcome.finalized) {
      result.status = ConvexFrictionStatus::kFailed;
      result.message = "Ipopt did not run (ApplicationReturnStatus " +
                       std::to_string(static_cast<int>(app_status)) + ")";
      return result;
    }
    result.status = outcome.status;
    result.f_min = f_ref * outcome.s;
    {
      std::ostringstream os;
      os << outcome.message << " (" << points.size() << " samples, " << round
         << " refinement rounds)";
      result.message = os.str();
    }

    // The multipliers of rows 0-2 are the twist about C in the chart: u_j is antiparallel to
    // (l_x - l_m r_jy, l_y + l_m r_jx) = v(P_j) with v(C) = (l_x, l_y), omega = l_m / extent.
    const Eigen::Vector3d& lam = outcome.lambda;
    const double omega = lam.z() / ext;
    // v(P) = (vx - omega y, vy + omega x) in the gripper frame must equal v(C) at P = C.
    Eigen::Vector3d xi(lam.x() + omega * cen.y(), lam.y() - omega * cen.x(), omega);
    // The overall sign of the multipliers depends on the solver's Lagrangian convention: choose
    // it so that friction dissipates, sum_j tau_j . v(P_j) < 0.
    double power = 0.0;
    for (size_t j = 0; j < points.size(); ++j) {
      const Eigen::Vector2d v(xi.x() - xi.z() * points[j].y(), xi.y() + xi.z() * points[j].x());
      power += line_load[j] * outcome.u[j].dot(v);
    }
    if (power > 0.0) {
      xi = -xi;
    }
    const Eigen::Vector3d scaled(xi.x(), xi.y(), xi.z() * ext);
    result.twist =
        scaled.norm() > 0.0 ? Eigen::Vector3d(scaled.normalized()) : Eigen::Vector3d::Zero();
    if (result.status != ConvexFrictionStatus::kSolved || round >= options.refine_levels ||
        xi.z() == 0.0) {
      return result;
    }

    // With K on or next to a lip, |v| has a kink (or nearly) between samples: the sampled
    // dissipation is then only O(h^2) accurate in f and O(h) in K, where it is spectrally
    // accurate elsewhere. Split every panel that lies within 1.5 of its lengths of K (this K,
    // from the coarser sampling, is off by a fraction of a sample spacing).
    const Eigen::Vector2d k(-xi.y() / xi.z(), xi.x() / xi.z());
    std::vector<detail::PanelId> next;
    bool refined = false;
    for (const detail::PanelId& id : panels) {
      const LipSample* s = sampling[id.cup].Panel(id.level, id.piece, id.index);
      double length = 0.0, dist = std::numeric_limits<double>::infinity();
      for (int i = 0; i < options.order; ++i) {
        length += s[i].weight;
        dist = std::min(dist, (s[i].point - k).norm());
      }
      if (id.level < options.refine_levels && dist < 1.5 * length) {
        for (int m = 0; m < detail::kRefineFactor; ++m) {
          next.push_back({id.cup, id.piece, id.level + 1, id.index * detail::kRefineFactor + m});
        }
        refined = true;
      } else {
        next.push_back(id);
      }
    }
    if (!refined) {
      return result;
    }
    panels = std::move(next);
  }
}

}  // namespace holdfast
