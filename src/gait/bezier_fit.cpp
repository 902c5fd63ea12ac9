#include "biped/gait/bezier_fit.hpp"

#include <Eigen/Dense>
#include <fmt/format.h>
#include <stdexcept>

namespace biped {

Vec5 stance_leg_phase(const ModelParams& model) {
  const double l1 = model.link[0].length_m, l2 = model.link[1].length_m;
  Vec5 c = Vec5::Zero();
  c[0] = 1.0;
  c[1] = -l2 / (l1 + l2);
  return c;
}

BezierGaitParams fit_bezier(const PhaseGait& gait, const Vec5& c, int degree, int samples) {
  if (degree < 1 || degree > 20)
    throw std::invalid_argument(fmt::format("fit_bezier: degree must be 1..20, got {}", degree));
  const int n = std::max(samples, degree + 2);
  Eigen::VectorXd theta(n);
  Eigen::MatrixXd Q(n, 4);
  for (int i = 0; i < n; ++i) {
    const PhaseSample p = gait.at(static_cast<double>(i) / (n - 1));
    theta[i] = c.dot(p.q);
    Q.row(i) = p.q.tail<4>().transpose();
  }
  const double t0 = theta[0], t1 = theta[n - 1], sg = t1 > t0 ? 1.0 : -1.0;
  for (int i = 1; i < n; ++i)
    if (!(sg * (theta[i] - theta[i - 1]) > 0.0))
      throw std::invalid_argument(fmt::format(
          "fit_bezier: the phase variable c . q is not strictly monotone over the phase gait (at tau = {:.3f})",
          static_cast<double>(i) / (n - 1)));
  // Bernstein basis at each sample's s, least squares per joint.
  Eigen::MatrixXd A(n, degree + 1);
  std::vector<double> unit(static_cast<std::size_t>(degree + 1), 0.0);
  for (int i = 0; i < n; ++i) {
    const double s = (theta[i] - t0) / (t1 - t0);
    for (int k = 0; k <= degree; ++k) {
      unit.assign(unit.size(), 0.0);
      unit[static_cast<std::size_t>(k)] = 1.0;
      A(i, k) = bezier_value(unit.data(), degree + 1, s);
    }
  }
  const Eigen::MatrixXd alpha = A.colPivHouseholderQr().solve(Q);
  BezierGaitParams p;
  p.phase_c = c;
  p.theta_plus_rad = t0;
  p.theta_minus_rad = t1;
  for (int j = 0; j < 4; ++j) {
    p.coefficients[j].resize(static_cast<std::size_t>(degree + 1));
    for (int k = 0; k <= degree; ++k) p.coefficients[j][static_cast<std::size_t>(k)] = alpha(k, j);
  }
  return p;
}

}  // namespace biped
