// The HZD gait design: the start, IPOPT on the transcription
// (src/design/transcription.hpp), the summary on a finer grid.
#include "biped/design/hzd_design.hpp"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <numbers>
#include <stdexcept>

#include "biped/gait/bezier_fit.hpp"
#include "transcription.hpp"

namespace biped {

using namespace design_detail;

std::vector<std::string> DesignSpec::problems(const std::string& pre) const {
  std::vector<std::string> out;
  auto need = [&](bool ok, const std::string& key, const std::string& msg) {
    if (!ok) out.push_back(pre + key + ": " + msg);
  };
  need(std::isfinite(step_length_m) && step_length_m > 0.0 && step_length_m <= 2.0, "step_length_m",
       fmt::format("must lie in (0, 2] m, got {}", step_length_m));
  need(std::isfinite(speed_mps) && speed_mps >= 0.0 && speed_mps <= 10.0, "speed_mps",
       fmt::format("must lie in [0, 10] m/s (0: free), got {}", speed_mps));
  need(degree >= 3 && degree <= 8, "degree", fmt::format("must be 3..8, got {}", degree));
  need(intervals >= 4 && intervals <= 400, "intervals", fmt::format("must be 4..400, got {}", intervals));
  need(std::isfinite(weight_torque_sq) && weight_torque_sq >= 0.0 && std::isfinite(weight_peak_torque) &&
           weight_peak_torque >= 0.0 && weight_torque_sq + weight_peak_torque > 0.0,
       "cost",
       fmt::format("weights must be >= 0 and not both 0, got torque_sq = {}, peak_torque = {}", weight_torque_sq,
                   weight_peak_torque));
  need(std::isfinite(mu) && mu > 0.0 && mu <= 2.0, "mu", fmt::format("must lie in (0, 2], got {}", mu));
  need(std::isfinite(min_normal_force_N) && min_normal_force_N >= 0.0, "min_normal_force_N",
       fmt::format("must be >= 0, got {}", min_normal_force_N));
  need(std::isfinite(clearance_m) && clearance_m >= 0.0 && clearance_m < 0.5, "clearance_m",
       fmt::format("must lie in [0, 0.5) m, got {}", clearance_m));
  need(std::isfinite(max_map_slope) && max_map_slope > 0.0 && max_map_slope < 1.0, "max_map_slope",
       fmt::format("must lie in (0, 1) (a stable orbit), got {}", max_map_slope));
  need(std::isfinite(min_phase_rate) && min_phase_rate > 0.0, "min_phase_rate",
       fmt::format("must be > 0, got {}", min_phase_rate));
  for (int j = 0; j < 4; ++j) {
    need(std::isfinite(torque_limit_Nm[j]) && torque_limit_Nm[j] > 0.0, "torque_limit_Nm",
         fmt::format("every entry must be > 0, got {} for q{}", torque_limit_Nm[j], j + 1));
    need(std::isfinite(joint_lower_rad[j]) && std::isfinite(joint_upper_rad[j]) &&
             joint_lower_rad[j] < joint_upper_rad[j],
         "joint_upper_rad",
         fmt::format("must exceed joint_lower_rad, got [{}, {}] for q{}", joint_lower_rad[j], joint_upper_rad[j],
                     j + 1));
  }
  need(max_iterations >= 1 && max_iterations <= 100000, "solver.max_iterations",
       fmt::format("must be 1..100000, got {}", max_iterations));
  need(std::isfinite(tolerance) && tolerance > 0.0 && tolerance <= 1.0, "solver.tolerance",
       fmt::format("must lie in (0, 1], got {}", tolerance));
  need(std::isfinite(max_time_s) && max_time_s > 0.0, "solver.max_time_s",
       fmt::format("must be > 0, got {}", max_time_s));
  need(print_level >= 0 && print_level <= 12, "solver.print_level", fmt::format("must be 0..12, got {}", print_level));
  for (const auto& s : start.problems(pre + "start.")) out.push_back(s);
  return out;
}

namespace design_detail {

BezierGaitParams gait_params(const Robot& r, const Layout& L, const Vec5& c, const double* x) {
  const Assembled<double> A = assemble(r, L, c, x);
  BezierGaitParams p;
  p.phase_c = c;
  p.theta_plus_rad = A.gait.theta_plus;
  p.theta_minus_rad = A.gait.theta_plus + A.gait.span;
  for (int j = 0; j < 4; ++j) p.coefficients[j].assign(A.gait.a[j], A.gait.a[j] + L.M + 1);
  return p;
}

}  // namespace design_detail

namespace {

// Everything one design needs, built once.
struct Problem {
  DesignSpec spec;
  Model model;
  Robot robot;
  Layout layout;
  Vec5 c;
  std::vector<double> x0, xlo, xhi, glo, ghi;
  mutable int evaluations = 0, derivative_evaluations = 0;
  mutable double derivative_time_s = 0.0;

  explicit Problem(const DesignSpec& sp) : spec(sp), model(sp.model), robot(model), c(stance_leg_phase(sp.model)) {
    const auto pr = sp.problems();
    if (!pr.empty()) {
      std::string msg = "invalid design:";
      for (const auto& s : pr) msg += "\n  " + s;
      throw std::invalid_argument(msg);
    }
    layout.M = sp.degree;
    layout.N = sp.intervals;
    layout.peak = sp.weight_peak_torque > 0.0;
    bounds(layout, spec, glo, ghi);
    start();
  }

  int n() const { return layout.n(); }
  int m() const { return layout.m(); }

  // The phase gait of spec.start at the step length, fitted; s_dot- so that s_dot >= the floor
  // over the step; the peak bound above the start's torques.
  void start() {
    PhaseGaitParams st = spec.start;
    st.step_length_m = spec.step_length_m;
    const PhaseGait pg(st, spec.model);
    const BezierGaitParams fit = fit_bezier(pg, c, layout.M);
    x0.assign(static_cast<std::size_t>(n()), 0.0);
    const Vec5 qm = pg.at(1.0).q;
    for (int i = 0; i < 5; ++i) x0[static_cast<std::size_t>(i)] = qm[i];
    for (int k = 2; k < layout.M; ++k)
      for (int j = 0; j < 4; ++j)
        x0[static_cast<std::size_t>(5 + 4 * (k - 2) + j)] = fit.coefficients[j][static_cast<std::size_t>(k)];
    const Assembled<double> A = assemble(robot, layout, c, x0.data());
    const double I0 = surface_point(robot, A.gait, 0.0).I;
    std::vector<SurfacePoint<double>> pts;
    for (int p = 0; p < layout.points(); ++p)
      pts.push_back(surface_point(robot, A.gait, static_cast<double>(p) / (layout.points() - 1)));
    std::vector<double> V;
    potential(pts, V);
    double need = 0.0;  // (I0 r w)^2 >= 4 s_dot_min^2 I^2 + 2 V at every point
    for (std::size_t p = 0; p < pts.size(); ++p)
      need = std::max(need, 4.0 * spec.min_phase_rate * spec.min_phase_rate * pts[p].I * pts[p].I + 2.0 * V[p]);
    const double w = std::max(2.0, 1.2 * std::sqrt(need) / std::abs(I0 * A.rate_ratio));
    x0[static_cast<std::size_t>(layout.w_index())] = w;
    DesignSummary s;
    double f;
    std::vector<double> g(static_cast<std::size_t>(m()));
    x0[static_cast<std::size_t>(layout.peak_index())] = 0.0;
    if (evaluate(robot, layout, spec, c, x0.data(), f, g.data(), &s))
      x0[static_cast<std::size_t>(layout.peak_index())] = 1.1 * s.peak_torque_Nm + 1.0;
    xlo.assign(x0.size(), -2.0 * std::numbers::pi);
    xhi.assign(x0.size(), 2.0 * std::numbers::pi);
    xlo[static_cast<std::size_t>(layout.w_index())] = 1e-2;
    xhi[static_cast<std::size_t>(layout.w_index())] = 100.0;
    // Without a peak-torque weight the bound is a constant (its rows are left out).
    const double peak0 = x0[static_cast<std::size_t>(layout.peak_index())];
    xlo[static_cast<std::size_t>(layout.peak_index())] = layout.peak ? 0.0 : peak0;
    xhi[static_cast<std::size_t>(layout.peak_index())] = layout.peak ? 1e4 : peak0;
  }

  bool values(const double* x, double& f, double* g) const {
    ++evaluations;
    return evaluate(robot, layout, spec, c, x, f, g);
  }
  bool derivatives(const double* x, double* grad, double* jac) const {
    const auto t0 = std::chrono::steady_clock::now();
    ++derivative_evaluations;
    std::vector<AD> xa(static_cast<std::size_t>(n())), ga(static_cast<std::size_t>(m()));
    for (int i = 0; i < n(); ++i) xa[static_cast<std::size_t>(i)] = AD::variable(x[i], i);
    AD f;
    const bool ok = evaluate(robot, layout, spec, c, xa.data(), f, ga.data());
    if (ok) {
      for (int i = 0; i < n(); ++i) grad[i] = f.d[static_cast<std::size_t>(i)];
      for (int r = 0; r < m(); ++r)
        for (int i = 0; i < n(); ++i) jac[r * n() + i] = ga[static_cast<std::size_t>(r)].d[static_cast<std::size_t>(i)];
    }
    derivative_time_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return ok;
  }

  // The worst violation of g at x on layout L (scaled by 1 + |bound|), its row's name.
  static std::pair<double, std::string> worst(const Layout& L, const std::vector<double>& g,
                                              const std::vector<double>& lo, const std::vector<double>& hi) {
    double w = 0.0;
    std::string where = "none";
    for (std::size_t r = 0; r < g.size(); ++r) {
      const double v = std::max({lo[r] - g[r], g[r] - hi[r], 0.0});
      if (v > w) w = v, where = constraint_name(L, static_cast<int>(r));
    }
    return {w, where};
  }
};

// IPOPT's view of the problem: dense Jacobian (the unknowns are few and every
// point depends on all of them through the coefficients and s_dot-).
class Nlp final : public Ipopt::TNLP {
 public:
  explicit Nlp(const Problem& p)
      : p_(p), grad_(static_cast<std::size_t>(p.n())), jac_(static_cast<std::size_t>(p.n() * p.m())) {}
  std::vector<double> solution;
  Ipopt::SolverReturn status = Ipopt::UNASSIGNED;

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = p_.n();
    m = p_.m();
    nnz_jac = n * m;
    nnz_h = 0;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index n, double* xl, double* xu, Ipopt::Index m, double* gl, double* gu) override {
    const double big = 1e19;  // IPOPT's infinity (nlp_upper_bound_inf)
    for (int i = 0; i < n; ++i)
      xl[i] = p_.xlo[static_cast<std::size_t>(i)], xu[i] = p_.xhi[static_cast<std::size_t>(i)];
    for (int r = 0; r < m; ++r) {
      gl[r] = std::max(p_.glo[static_cast<std::size_t>(r)], -big);
      gu[r] = std::min(p_.ghi[static_cast<std::size_t>(r)], big);
    }
    return true;
  }
  bool get_starting_point(Ipopt::Index n, bool, double* x0, bool, double*, double*, Ipopt::Index, bool,
                          double*) override {
    std::copy(p_.x0.begin(), p_.x0.begin() + n, x0);
    return true;
  }
  bool eval_f(Ipopt::Index, const double* x, bool new_x, double& f) override {
    if (!values(x, new_x)) return false;
    f = f_;
    return true;
  }
  bool eval_g(Ipopt::Index, const double* x, bool new_x, Ipopt::Index m, double* g) override {
    if (!values(x, new_x)) return false;
    std::copy(g_.begin(), g_.begin() + m, g);
    return true;
  }
  bool eval_grad_f(Ipopt::Index n, const double* x, bool new_x, double* grad) override {
    if (!jacobian(x, new_x)) return false;
    std::copy(grad_.begin(), grad_.begin() + n, grad);
    return true;
  }
  bool eval_jac_g(Ipopt::Index n, const double* x, bool new_x, Ipopt::Index m, Ipopt::Index, Ipopt::Index* iRow,
                  Ipopt::Index* jCol, double* values) override {
    if (!values) {
      for (int r = 0; r < m; ++r)
        for (int i = 0; i < n; ++i) iRow[r * n + i] = r, jCol[r * n + i] = i;
      return true;
    }
    if (!jacobian(x, new_x)) return false;
    std::copy(jac_.begin(), jac_.end(), values);
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn st, Ipopt::Index n, const double* xs, const double*, const double*,
                         Ipopt::Index, const double*, const double*, double, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    status = st;
    solution.assign(xs, xs + n);
  }

 private:
  // new_x from IPOPT says whether x changed since the last call of any eval_*.
  bool values(const double* x, bool new_x) {
    if (new_x) have_values_ = have_jac_ = false;
    if (!have_values_) {
      g_.resize(static_cast<std::size_t>(p_.m()));
      values_ok_ = p_.values(x, f_, g_.data());
      have_values_ = true;
    }
    return values_ok_;
  }
  bool jacobian(const double* x, bool new_x) {
    if (new_x) have_values_ = have_jac_ = false;
    if (!have_jac_) {
      jac_ok_ = p_.derivatives(x, grad_.data(), jac_.data());
      have_jac_ = true;
    }
    return jac_ok_;
  }
  const Problem& p_;
  double f_ = 0.0;
  std::vector<double> g_, grad_, jac_;
  bool have_values_ = false, have_jac_ = false, values_ok_ = false, jac_ok_ = false;
};

const char* status_name(Ipopt::SolverReturn s) {
  switch (s) {
    case Ipopt::SUCCESS: return "solved";
    case Ipopt::MAXITER_EXCEEDED: return "maximum iterations exceeded (design.solver.max_iterations)";
    case Ipopt::CPUTIME_EXCEEDED: return "time limit exceeded (design.solver.max_time_s)";
    case Ipopt::STOP_AT_TINY_STEP: return "stopped at a tiny step";
    case Ipopt::STOP_AT_ACCEPTABLE_POINT: return "solved to acceptable level";
    case Ipopt::LOCAL_INFEASIBILITY: return "converged to a locally infeasible point";
    case Ipopt::RESTORATION_FAILURE: return "restoration phase failed";
    case Ipopt::DIVERGING_ITERATES: return "iterates diverging";
    case Ipopt::INVALID_NUMBER_DETECTED: return "invalid number in the model's values";
    default: return "IPOPT failed";
  }
}

}  // namespace

DesignResult design_gait(const DesignSpec& spec) {
  const auto t0 = std::chrono::steady_clock::now();
  const Problem prob(spec);
  Ipopt::SmartPtr<Nlp> nlp = new Nlp(prob);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", spec.print_level);
  app->Options()->SetStringValue("sb", "yes");  // no banner
  app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  // 50 pairs (IPOPT's default 6): the paper design 76 iterations instead of > 3000 (docs/DESIGN.md).
  app->Options()->SetIntegerValue("limited_memory_max_history", 50);
  app->Options()->SetNumericValue("tol", spec.tolerance);
  app->Options()->SetNumericValue("constr_viol_tol", 1e-9);
  app->Options()->SetIntegerValue("max_iter", spec.max_iterations);
  app->Options()->SetNumericValue("max_cpu_time", spec.max_time_s);
  DesignResult res;
  if (app->Initialize() != Ipopt::Solve_Succeeded) throw std::runtime_error("design: IPOPT failed to initialise");
  const Ipopt::ApplicationReturnStatus st = app->OptimizeTNLP(Ipopt::GetRawPtr(nlp));
  res.iterations = Ipopt::IsValid(app->Statistics()) ? app->Statistics()->IterationCount() : 0;
  res.status = status_name(nlp->status);
  res.converged = st == Ipopt::Solve_Succeeded || st == Ipopt::Solved_To_Acceptable_Level;
  const std::vector<double> x = nlp->solution.empty() ? prob.x0 : nlp->solution;
  res.gait = gait_params(prob.robot, prob.layout, prob.c, x.data());

  // The summary on a grid 8 times finer than the nodes, and the worst constraint there.
  Layout fine = prob.layout;
  fine.N = 8 * prob.layout.N;
  std::vector<double> glo, ghi, g(static_cast<std::size_t>(fine.m()));
  bounds(fine, spec, glo, ghi, false);
  double f = 0.0;
  if (evaluate(prob.robot, fine, spec, prob.c, x.data(), f, g.data(), &res.summary)) {
    const auto [w, where] = Problem::worst(fine, g, glo, ghi);
    res.summary.max_violation = w;
    res.summary.max_violation_where = where;
    res.summary.fine_cost = f;
  } else {
    res.summary.max_violation = std::numeric_limits<double>::infinity();
    res.summary.max_violation_where = "phase_rate: the orbit does not reach the end of the step";
  }
  // On the nodes: the worst violated constraint named for a failure.
  std::vector<double> gn(static_cast<std::size_t>(prob.m()));
  double fn = 0.0;
  if (evaluate(prob.robot, prob.layout, spec, prob.c, x.data(), fn, gn.data(), static_cast<DesignSummary*>(nullptr))) {
    const auto [w, where] = Problem::worst(prob.layout, gn, prob.glo, prob.ghi);
    if (w > 1e-6) {
      res.converged = false;
      res.worst = fmt::format("{} (violated by {:.3g})", where, w);
    }
  } else {
    res.converged = false;
    res.worst = "phase_rate: the orbit stops before the end of the step";
  }
  res.summary.zd = zero_dynamics(prob.model, res.gait, 400);
  res.evaluations = prob.evaluations;
  res.derivative_evaluations = prob.derivative_evaluations;
  res.derivative_time_s = prob.derivative_time_s;
  res.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

DesignProblemProbe design_probe(const DesignSpec& spec) {
  const Problem prob(spec);
  DesignProblemProbe p;
  p.spec = spec;
  p.x0 = prob.x0;
  for (int r = 0; r < prob.m(); ++r) p.constraint_names.push_back(constraint_name(prob.layout, r));
  return p;
}

bool DesignProblemProbe::eval(const std::vector<double>& x, double& f, std::vector<double>& g) const {
  const Problem prob(spec);
  g.assign(static_cast<std::size_t>(prob.m()), 0.0);
  return prob.values(x.data(), f, g.data());
}

bool DesignProblemProbe::jacobian(const std::vector<double>& x, std::vector<double>& grad,
                                  std::vector<double>& jac) const {
  const Problem prob(spec);
  grad.assign(static_cast<std::size_t>(prob.n()), 0.0);
  jac.assign(static_cast<std::size_t>(prob.n() * prob.m()), 0.0);
  return prob.derivatives(x.data(), grad.data(), jac.data());
}

}  // namespace biped
