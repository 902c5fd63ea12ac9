#include "biped/model/impact.hpp"

#include <fmt/format.h>

namespace biped {

std::string ImpactResult::problem() const {
  if (!normal_ok) return fmt::format("ground would pull the landing foot: F_y = {:.4g} N s <= 0", impulse[1]);
  if (!friction_ok)
    return fmt::format("landing foot would slip: |F_x| / F_y = {:.4g} > mu = {}", std::abs(impulse[0]) / impulse[1],
                       mu);
  if (!liftoff_ok)
    return fmt::format("old stance foot does not lift off: vertical velocity {:.4g} m/s <= 0", base_velocity_plus[1]);
  return {};
}

ImpactResult impact_map(const Model& model, const Vec5& theta, const Vec5& dtheta, double mu) {
  using Mat7 = Eigen::Matrix<double, 7, 7>;
  using Mat9 = Eigen::Matrix<double, 9, 9>;
  using Vec9 = Eigen::Matrix<double, 9, 1>;
  const double M = model.total_mass();
  const Mat5 H = model.mass_matrix(theta);
  const Mat25 Jc = model.jacobian(Point::Com, theta);
  const Mat25 Jf = model.jacobian(Point::SwingFoot, theta);

  Mat7 De = Mat7::Zero();
  De.topLeftCorner<5, 5>() = H;
  De.topRightCorner<5, 2>() = M * Jc.transpose();
  De.bottomLeftCorner<2, 5>() = M * Jc;
  De.bottomRightCorner<2, 2>() = M * Mat2::Identity();
  Eigen::Matrix<double, 2, 7> E2;
  E2.leftCols<5>() = Jf;
  E2.rightCols<2>() = Mat2::Identity();

  Mat9 K = Mat9::Zero();
  K.topLeftCorner<7, 7>() = De;
  K.block<7, 2>(0, 7) = -E2.transpose();
  K.block<2, 7>(7, 0) = E2;
  Eigen::Matrix<double, 7, 1> dqe_minus = Eigen::Matrix<double, 7, 1>::Zero();
  dqe_minus.head<5>() = dtheta;
  Vec9 rhs = Vec9::Zero();
  rhs.head<7>() = De * dqe_minus;
  const Vec9 sol = K.fullPivLu().solve(rhs);

  ImpactResult r;
  r.mu = mu;
  r.dtheta_plus = sol.head<5>();
  r.base_velocity_plus = sol.segment<2>(5);
  r.impulse = sol.tail<2>();
  r.ke_before_J = 0.5 * dqe_minus.dot(De * dqe_minus);
  const Eigen::Matrix<double, 7, 1> dqe_plus = sol.head<7>();
  r.ke_after_J = 0.5 * dqe_plus.dot(De * dqe_plus);
  r.normal_ok = r.impulse[1] > 0.0;
  r.friction_ok = r.normal_ok && std::abs(r.impulse[0]) <= mu * r.impulse[1];
  r.liftoff_ok = r.base_velocity_plus[1] > 0.0;
  return r;
}

ImpactTransition impact_and_relabel(const Model& model, const Vec5& q_minus, const Vec5& dq_minus, double mu) {
  ImpactTransition tr;
  const Vec5 theta = to_absolute(q_minus);
  tr.impact = impact_map(model, theta, to_absolute(dq_minus), mu);
  tr.q_plus = to_relative(relabel_absolute(theta));
  tr.dq_plus = to_relative(relabel_absolute(tr.impact.dtheta_plus));
  return tr;
}

double angular_momentum_about(const Model& model, const Vec5& theta, const Vec5& dtheta, const Vec2& v_base,
                              const Vec2& p) {
  double L = 0.0;
  for (int i = 0; i < 5; ++i) {
    const LinkParams& lk = model.params().link[i];
    const Vec2 r = model.link_com_position(i, theta) - p;
    const Vec2 v = model.link_com_jacobian(i, theta) * dtheta + v_base;
    // A link whose angle is measured from the upward vertical turns clockwise
    // when its angle grows; one measured from the downward vertical, counter-clockwise.
    const double omega = -kLinkUp[i] * dtheta[i];
    L += lk.mass_kg * (r[0] * v[1] - r[1] * v[0]) + lk.inertia_kgm2 * omega;
  }
  return L;
}

}  // namespace biped
