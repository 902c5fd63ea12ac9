#include "biped/design/zero_dynamics.hpp"

#include <algorithm>
#include <cmath>

#include "surface.hpp"

namespace biped {

using namespace design_detail;

ZeroDynamics zero_dynamics(const Model& model, const BezierGaitParams& params, int intervals) {
  const Robot r(model);
  const Gait<double> g = gait_of<double>(params);
  const int n = 2 * intervals + 1;
  std::vector<SurfacePoint<double>> pts;
  pts.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) pts.push_back(surface_point(r, g, static_cast<double>(i) / (n - 1)));
  std::vector<double> V;
  potential(pts, V);

  ZeroDynamics zd;
  const EndImpact<double> e = end_impact(r, g);
  // Post-impact state against the surface at s = 0.
  double q0[5], d0[5], dd[5];
  surface(g, 0.0, q0, d0, dd);
  const double span = g.span;
  double cv = 0.0;
  for (int i = 0; i < 5; ++i) cv += g.c[i] * e.v_plus[i];
  zd.rate_ratio = cv / span;
  for (int i = 0; i < 5; ++i) {
    zd.position_defect = std::max(zd.position_defect, std::abs(e.q_plus[i] - q0[i]));
    zd.velocity_defect = std::max(zd.velocity_defect, std::abs(e.v_plus[i] / zd.rate_ratio - d0[i]));
  }
  zd.I_plus = pts.front().I;
  zd.I_minus = pts.back().I;
  zd.delta = zd.I_plus * zd.rate_ratio / zd.I_minus;
  zd.slope = zd.delta * zd.delta;
  zd.V_end = V.back();
  zd.V_max = *std::max_element(V.begin(), V.end());
  zd.exists = zd.delta > 0.0 && zd.slope < 1.0 && zd.V_end < 0.0;
  if (zd.exists) {
    zd.zeta_minus = -zd.V_end / (1.0 - zd.slope);
    zd.exists = zd.slope * zd.zeta_minus > zd.V_max;
  }
  if (!zd.exists) return zd;
  const double zeta_plus = zd.slope * zd.zeta_minus;
  zd.sdot_minus = std::sqrt(2.0 * zd.zeta_minus) / std::abs(zd.I_minus);
  zd.sdot_plus = zd.rate_ratio * zd.sdot_minus;
  zd.s.resize(static_cast<std::size_t>(n));
  zd.sdot.resize(zd.s.size());
  zd.u.resize(zd.s.size());
  zd.force.resize(zd.s.size());
  for (std::size_t i = 0; i < zd.s.size(); ++i) {
    const SurfacePoint<double>& p = pts[i];
    const double sd2 = 2.0 * (zeta_plus - V[i]) / (p.I * p.I);
    zd.s[i] = p.s;
    zd.sdot[i] = std::sqrt(std::max(sd2, 0.0));
    for (int j = 0; j < 4; ++j) zd.u[i][j] = p.Ua[j] * sd2 + p.Ub[j];
    for (int k = 0; k < 2; ++k) zd.force[i][k] = p.Fa[k] * sd2 + p.Fb[k];
  }
  // The step's duration, int ds / s_dot, Simpson over each interval.
  const double h = 1.0 / intervals;
  for (int i = 0; i + 2 < n; i += 2)
    zd.step_time_s += h / 6.0 * (1.0 / zd.sdot[i] + 4.0 / zd.sdot[i + 1] + 1.0 / zd.sdot[i + 2]);
  return zd;
}

double restricted_map(const ZeroDynamics& zd, double zeta_minus) { return zd.slope * zeta_minus - zd.V_end; }

double zeta_of(const Model& model, const Vec5& q, const Vec5& dq) {
  const double sigma = (relative_dynamics(model, q, dq).H * dq)[0];
  return 0.5 * sigma * sigma;
}

}  // namespace biped
