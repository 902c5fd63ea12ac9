#pragma once
// Internal to src/design: the HZD transcription of include/biped/design/hzd_design.hpp,
// its unknowns x, constraints g (with bounds and names) and cost f, templated on
// the scalar (double for values, Dual<kMaxUnknowns> for the exact Jacobian).
#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "biped/design/hzd_design.hpp"
#include "surface.hpp"

namespace biped::design_detail {

inline constexpr int kMaxUnknowns = 32;  // 4 M - 1 for M <= 8
using AD = Dual<kMaxUnknowns>;

// Per sample point of the step, in this order; the peak-torque rows only with a
// peak-torque weight (else the bound is fixed and they are left out).
enum PointRow {
  kNormal,
  kFrictionFwd,
  kFrictionBack,
  kPhaseRate,
  kInertia,
  kClearance,
  kTorque0,
  kJoint0 = kTorque0 + 4,
  kPeakPlus0 = kJoint0 + 4,
  kPeakMinus0 = kPeakPlus0 + 4,
  kPointRowsPeak = kPeakMinus0 + 4
};
// Once per step.
enum GlobalRow {
  kFootHeight,
  kStepLength,
  kPeriodic,
  kDelta,
  kRateRatio,
  kPhaseSpan,
  kImpulseY,
  kImpulseFwd,
  kImpulseBack,
  kOldFootLift,
  kLandingDown,
  kSpeed,
  kGlobalRows
};

struct Layout {
  int M = 6, N = 20;
  bool peak = false;  // the peak-torque rows
  int rows() const { return peak ? kPointRowsPeak : kPeakPlus0; }
  int n() const { return 4 * M - 1; }  // q- (5), alpha_2..alpha_{M-1} (4 (M - 2)), s_dot-, peak
  int w_index() const { return 5 + 4 * (M - 2); }
  int peak_index() const { return w_index() + 1; }
  int points() const { return 2 * N + 1; }  // the quadrature's: the intervals' ends and middles
  int nodes() const { return 2 * N + 1; }   // the constraints': every quadrature point
  int m() const { return nodes() * rows() + kGlobalRows; }
};

inline std::string constraint_name(const Layout& L, int row) {
  static const char* point_names[6] = {"normal_force", "friction_forward", "friction_backward",
                                       "phase_rate",   "inertia",          "swing_foot_clearance"};
  static const char* global_names[kGlobalRows] = {
      "landing_foot_height",      "step_length",          "periodic_orbit",        "impact_momentum_ratio",
      "post_impact_phase_rate",   "phase_span",           "impact_impulse_normal", "impact_friction_forward",
      "impact_friction_backward", "old_stance_foot_lift", "landing_foot_descends", "speed"};
  if (row >= L.nodes() * L.rows()) return global_names[row - L.nodes() * L.rows()];
  const int p = row / L.rows(), k = row % L.rows();
  const double s = static_cast<double>(p) / (2 * L.N);
  std::string what;
  if (k < 6)
    what = point_names[k];
  else if (k < kJoint0)
    what = fmt::format("torque_q{}", k - kTorque0 + 1);
  else if (k < kPeakPlus0)
    what = fmt::format("joint_limit_q{}", k - kJoint0 + 1);
  else
    what = fmt::format("peak_torque_q{}", (k - kPeakPlus0) % 4 + 1);
  return fmt::format("{} at s = {:.4f}", what, s);
}

// The solver's nodes hold the bounds tightened by a back-off, so that the orbit
// holds them between nodes too (the summary checks the plain bounds on a finer grid;
// tests/test_design.cpp at every RK4 sample of a simulated walk).
struct Backoff {
  double normal_N = 0.5, clearance_m = 2e-4, joint_rad = 1e-3, torque_fraction = 5e-3;
};

// The bounds of g (with `backoff`: the solver's; without: the specification's).
inline void bounds(const Layout& L, const DesignSpec& sp, std::vector<double>& lo, std::vector<double>& hi,
                   bool backoff = true) {
  const double inf = std::numeric_limits<double>::infinity();
  const Backoff b0 = backoff ? Backoff{} : Backoff{0.0, 0.0, 0.0, 0.0};
  lo.assign(static_cast<std::size_t>(L.m()), 0.0);
  hi.assign(lo.size(), inf);
  for (int p = 0; p < L.nodes(); ++p) {
    const std::size_t b = static_cast<std::size_t>(p * L.rows());
    lo[b + kNormal] = b0.normal_N;
    lo[b + kInertia] = 1e-3;
    lo[b + kClearance] = p == 0 || p == 2 * L.N ? -inf : b0.clearance_m;  // the feet are on the ground at the ends
    for (int j = 0; j < 4; ++j) {
      lo[b + kTorque0 + j] = -sp.torque_limit_Nm[j] * (1.0 - b0.torque_fraction);
      hi[b + kTorque0 + j] = sp.torque_limit_Nm[j] * (1.0 - b0.torque_fraction);
      lo[b + kJoint0 + j] = sp.joint_lower_rad[j] + b0.joint_rad;
      hi[b + kJoint0 + j] = sp.joint_upper_rad[j] - b0.joint_rad;
    }
  }
  const std::size_t g = static_cast<std::size_t>(L.nodes() * L.rows());
  hi[g + kFootHeight] = 0.0;
  hi[g + kStepLength] = 0.0;
  hi[g + kPeriodic] = 0.0;
  lo[g + kDelta] = 0.05;
  hi[g + kDelta] = std::sqrt(sp.max_map_slope);
  lo[g + kRateRatio] = 0.05;
  lo[g + kPhaseSpan] = 0.05;
  lo[g + kImpulseY] = 1e-3;
  lo[g + kOldFootLift] = 1e-3;
  lo[g + kLandingDown] = -inf;
  hi[g + kLandingDown] = -1e-3;
  if (sp.speed_mps > 0.0) {
    hi[g + kSpeed] = 0.0;
  } else {
    lo[g + kSpeed] = -inf;
  }
}

// The gait of x (impact invariance substituted) and the impact, per unit s_dot-.
template <class T>
struct Assembled {
  Gait<T> gait;
  EndImpact<T> impact;
  T rate_ratio;
};

template <class T>
Assembled<T> assemble(const Robot& r, const Layout& L, const Vec5& c, const T* x) {
  Assembled<T> A;
  Gait<T>& g = A.gait;
  g.M = L.M;
  g.c = c;
  T qm[5], qp[5];
  for (int i = 0; i < 5; ++i) qm[i] = x[i];
  for (int i = 0; i < 5; ++i) {
    qp[i] = T(0.0);
    for (int j = 0; j < 5; ++j) qp[i] += r.relabel(i, j) * qm[j];
  }
  T theta_minus(0.0), theta_plus(0.0);
  for (int i = 0; i < 5; ++i) {
    theta_minus += c[i] * qm[i];
    theta_plus += c[i] * qp[i];
  }
  g.theta_plus = theta_plus;
  g.span = theta_minus - theta_plus;
  for (int j = 0; j < 4; ++j) {
    g.a[j][L.M] = qm[j + 1];
    g.a[j][0] = qp[j + 1];
    for (int k = 2; k < L.M; ++k) g.a[j][k] = x[5 + 4 * (k - 2) + j];
    g.a[j][1] = g.a[j][0];  // provisional: end_impact() reads only alpha_{M-1}, alpha_M
  }
  A.impact = end_impact(r, g);
  T cv(0.0);
  for (int i = 0; i < 5; ++i) cv += c[i] * A.impact.v_plus[i];
  A.rate_ratio = cv / g.span;
  // Phi'(0) = v+ / r: h_d'(0) = M (alpha_1 - alpha_0).
  for (int j = 0; j < 4; ++j) g.a[j][1] = g.a[j][0] + A.impact.v_plus[j + 1] / (double(L.M) * A.rate_ratio);
  return A;
}

// f and g at x; false where the orbit is undefined (s_dot^2 <= 0 at a point).
// `peak_out`: the largest |u_j| over the points (the start's peak bound).
template <class T>
bool evaluate(const Robot& r, const Layout& L, const DesignSpec& sp, const Vec5& c, const T* x, T& f, T* g,
              DesignSummary* summary = nullptr) {
  const Assembled<T> A = assemble(r, L, c, x);
  const int n = L.points();
  std::vector<SurfacePoint<T>> pts;
  pts.reserve(static_cast<std::size_t>(n));
  for (int p = 0; p < n; ++p) pts.push_back(surface_point(r, A.gait, static_cast<double>(p) / (n - 1)));
  std::vector<T> V;
  potential(pts, V);
  const T w = x[L.w_index()], peak = x[L.peak_index()];
  const T sdot_plus = A.rate_ratio * w;
  const T zeta_plus = 0.5 * (pts.front().I * sdot_plus) * (pts.front().I * sdot_plus);
  std::vector<T> inv_sdot(static_cast<std::size_t>(n)), usq(inv_sdot.size()), power(inv_sdot.size());
  const double h = 1.0 / L.N;
  for (int p = 0; p < n; ++p) {
    const SurfacePoint<T>& P = pts[static_cast<std::size_t>(p)];
    const T sd2 = 2.0 * (zeta_plus - V[static_cast<std::size_t>(p)]) / (P.I * P.I);
    if (!(value_of(sd2) > 0.0)) return false;
    inv_sdot[static_cast<std::size_t>(p)] = T(1.0) / sqrt(sd2);
    T* gp = g + p * L.rows();
    const T Fx = P.Fa[0] * sd2 + P.Fb[0], Fy = P.Fa[1] * sd2 + P.Fb[1];
    gp[kNormal] = Fy - sp.min_normal_force_N;
    gp[kFrictionFwd] = sp.mu * Fy - Fx;
    gp[kFrictionBack] = sp.mu * Fy + Fx;
    gp[kPhaseRate] = sd2 - sp.min_phase_rate * sp.min_phase_rate;
    gp[kInertia] = P.I;
    const double bump = 4.0 * P.s * (1.0 - P.s);
    gp[kClearance] = P.foot_y - sp.clearance_m * bump * bump;
    T u2(0.0), pw(0.0);
    for (int j = 0; j < 4; ++j) {
      const T u = P.Ua[j] * sd2 + P.Ub[j];
      gp[kTorque0 + j] = u;
      gp[kJoint0 + j] = P.q[j + 1];
      if (L.peak) {
        gp[kPeakPlus0 + j] = peak - u;
        gp[kPeakMinus0 + j] = peak + u;
      }
      u2 += u * u;
      pw += abs(u * P.d1[j + 1]);
    }
    usq[static_cast<std::size_t>(p)] = u2;
    power[static_cast<std::size_t>(p)] = pw;
    if (summary) {
      const double fy = value_of(Fy), fx = value_of(Fx);
      summary->min_normal_force_N = p == 0 ? fy : std::min(summary->min_normal_force_N, fy);
      summary->max_friction_ratio = std::max(p == 0 ? 0.0 : summary->max_friction_ratio, std::abs(fx) / fy);
      for (int j = 0; j < 4; ++j)
        summary->peak_torque_Nm =
            std::max(p == 0 && j == 0 ? 0.0 : summary->peak_torque_Nm, std::abs(value_of(gp[kTorque0 + j])));
    }
  }
  // Simpson over each interval: the step time int ds / s_dot, int |u|^2 dt = int |u|^2 / s_dot ds,
  // and the positive work int sum |u_j dq_j/ds| ds (dq = Phi' ds).
  T time(0.0), usq_int(0.0), work(0.0);
  for (int p = 0; p + 2 < n; p += 2) {
    const std::size_t a = static_cast<std::size_t>(p);
    time += (h / 6.0) * (inv_sdot[a] + 4.0 * inv_sdot[a + 1] + inv_sdot[a + 2]);
    usq_int += (h / 6.0) * (usq[a] * inv_sdot[a] + 4.0 * usq[a + 1] * inv_sdot[a + 1] + usq[a + 2] * inv_sdot[a + 2]);
    work += (h / 6.0) * (power[a] + 4.0 * power[a + 1] + power[a + 2]);
  }
  T* gg = g + L.nodes() * L.rows();
  const EndImpact<T>& e = A.impact;
  const SurfacePoint<T>& end = pts.back();
  gg[kFootHeight] = e.foot_position[1];
  gg[kStepLength] = e.foot_position[0] - sp.step_length_m;
  // zeta(1) = zeta- = (I(1) w)^2 / 2, divided by I(1)^2 / 2: s_dot(1)^2 - w^2.
  gg[kPeriodic] = 2.0 * (zeta_plus - V.back()) / (end.I * end.I) - w * w;
  gg[kDelta] = pts.front().I * A.rate_ratio / end.I;
  gg[kRateRatio] = A.rate_ratio;
  gg[kPhaseSpan] = A.gait.span;
  gg[kImpulseY] = e.impulse[1] * w;
  gg[kImpulseFwd] = (sp.mu * e.impulse[1] - e.impulse[0]) * w;
  gg[kImpulseBack] = (sp.mu * e.impulse[1] + e.impulse[0]) * w;
  gg[kOldFootLift] = e.base_velocity[1] * w;
  gg[kLandingDown] = e.foot_velocity[1] * w;
  gg[kSpeed] = sp.step_length_m / time - sp.speed_mps;
  const double mg = r.mass * r.g;
  f = sp.weight_torque_sq * usq_int / sp.step_length_m + sp.weight_peak_torque * peak;
  if (summary) {
    summary->cost = value_of(f);
    summary->torque_sq_per_m = value_of(usq_int) / sp.step_length_m;
    summary->step_length_m = value_of(e.foot_position[0]);
    summary->step_time_s = value_of(time);
    summary->speed_mps = summary->step_length_m / summary->step_time_s;
    summary->cost_of_transport = value_of(work) / (mg * summary->step_length_m);
    const double iy = value_of(e.impulse[1]) * value_of(w);
    summary->impact_impulse_y_Ns = iy;
    summary->impact_friction_ratio = std::abs(value_of(e.impulse[0])) / value_of(e.impulse[1]);
    summary->old_foot_lift_mps = value_of(e.base_velocity[1]) * value_of(w);
  }
  return true;
}

// The gait of x as parameters.
BezierGaitParams gait_params(const Robot& r, const Layout& L, const Vec5& c, const double* x);

}  // namespace biped::design_detail
