#include "biped/gait/bezier_gait.hpp"

#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

namespace biped {

std::vector<std::string> BezierGaitParams::problems(const std::string& prefix) const {
  std::vector<std::string> out;
  for (int i = 0; i < 5; ++i)
    if (!std::isfinite(phase_c[i]))
      out.push_back(fmt::format("{}phase.c: every entry must be finite, got c[{}] = {}", prefix, i, phase_c[i]));
  if (std::isfinite(phase_c[0]) && !(std::abs(phase_c[0]) > 1e-9))
    out.push_back(
        fmt::format("{}phase.c: c[0] (the ankle q0's weight) must be nonzero, so theta = c . q and q1..q4 "
                    "determine q0; got {}",
                    prefix, phase_c[0]));
  if (!std::isfinite(theta_plus_rad) || !std::isfinite(theta_minus_rad) ||
      !(std::abs(theta_minus_rad - theta_plus_rad) > 1e-6))
    out.push_back(
        fmt::format("{}phase: theta_minus_rad - theta_plus_rad must be finite and nonzero (|.| > 1e-6), got "
                    "theta_plus_rad = {}, theta_minus_rad = {}",
                    prefix, theta_plus_rad, theta_minus_rad));
  const std::size_t n = coefficients[0].size();
  static const char* names[4] = {"q1", "q2", "q3", "q4"};
  for (int j = 0; j < 4; ++j) {
    const auto& a = coefficients[j];
    if (a.size() < 2 || a.size() > 21)
      out.push_back(fmt::format("{}coefficients.{}: needs 2..21 coefficients (degree 1..20), got {}", prefix, names[j],
                                a.size()));
    else if (a.size() != n)
      out.push_back(
          fmt::format("{}coefficients.{}: every joint needs the same number of coefficients ({} for q1), got {}",
                      prefix, names[j], n, a.size()));
    for (std::size_t k = 0; k < a.size(); ++k)
      if (!std::isfinite(a[k]) || std::abs(a[k]) > 10.0)
        out.push_back(fmt::format("{}coefficients.{}[{}]: must be finite with |alpha| <= 10 rad, got {}", prefix,
                                  names[j], k, a[k]));
  }
  return out;
}

BezierGait::BezierGait(const BezierGaitParams& p) : p_(p) {
  const auto pr = p_.problems("gait.");
  if (!pr.empty()) {
    std::string msg = "invalid bezier gait:";
    for (const auto& s : pr) msg += "\n  " + s;
    throw std::invalid_argument(msg);
  }
}

BezierSample BezierGait::at(double s) const {
  BezierSample out;
  out.s = s;
  const int n = p_.degree() + 1;
  for (int j = 0; j < 4; ++j) bezier_jet(p_.coefficients[j].data(), n, s, out.h[j], out.h1[j], out.h2[j]);
  return out;
}

BezierPhase BezierGait::phase_of(const Vec5& q, const Vec5& dq) const {
  const double span = p_.theta_minus_rad - p_.theta_plus_rad;
  BezierPhase ph;
  ph.grad_q = p_.phase_c / span;
  ph.s = (p_.phase_c.dot(q) - p_.theta_plus_rad) / span;
  ph.ds = ph.grad_q.dot(dq);
  return ph;
}

Vec5 BezierGait::dq_ds(double s) const {
  const BezierSample b = at(s);
  const Vec5& c = p_.phase_c;
  Vec5 d;
  d.tail<4>() = b.h1;
  d[0] = (p_.theta_minus_rad - p_.theta_plus_rad - c.tail<4>().dot(b.h1)) / c[0];
  return d;
}

void BezierGait::state_at(double s, double s_dot, Vec5& q, Vec5& dq) const {
  const BezierSample b = at(s);
  const Vec5& c = p_.phase_c;
  const double theta = p_.theta_plus_rad + s * (p_.theta_minus_rad - p_.theta_plus_rad);
  q.tail<4>() = b.h;
  q[0] = (theta - c.tail<4>().dot(b.h)) / c[0];
  dq = dq_ds(s) * s_dot;
}

}  // namespace biped
