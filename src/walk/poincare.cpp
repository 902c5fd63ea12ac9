#include "biped/walk/poincare.hpp"

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

namespace biped {

bool ReturnMap::lift(const Vec9& z, Vec5& q, Vec5& dq) const {
  // Find q0 with the swing foot (the old stance foot) on the ground, for the
  // true robot's kinematics, by Newton from the nominal post-impact ankle angle.
  const Model m = setup->plant->model_at(0.0);
  q[0] = 0.0;
  q.tail<4>() = z.head<4>();
  dq = z.tail<5>();
  // Start from the angle that puts the hip behind the stance foot.
  q[0] = -0.25;
  for (int it = 0; it < 50; ++it) {
    const Vec5 th = to_absolute(q);
    const double y = m.position(Point::SwingFoot, th)[1];
    // d y / d q0: all absolute angles move with q0 (theta = S q; column 0 of S).
    const double dy = (m.jacobian(Point::SwingFoot, th) * S_matrix().col(0))[0 + 1];
    if (std::abs(y) < 1e-14) return true;
    if (dy == 0.0) return false;
    q[0] -= y / dy;
  }
  return std::abs(m.position(Point::SwingFoot, to_absolute(q))[1]) < 1e-12;
}

Vec9 ReturnMap::project(const Vec5& q, const Vec5& dq) {
  Vec9 z;
  z.head<4>() = q.tail<4>();
  z.tail<5>() = dq;
  return z;
}

std::optional<Vec9> ReturnMap::operator()(const Vec9& z, StepStats* stats) const {
  Vec5 q, dq;
  if (!lift(z, q, dq)) return std::nullopt;
  WalkOptions o = options;
  o.max_steps = 1;
  o.record = false;
  o.stop_on_contact_violation = false;  // the map is of the pinned-foot model, contact or not
  const WalkResult r = simulate_walk(*setup, q, dq, o);
  if (r.steps.empty() || !r.steps.back().impact_valid) return std::nullopt;
  if (stats) *stats = r.steps.back();
  return project(r.steps.back().q_plus, r.steps.back().dq_plus);
}

FixedPointResult find_fixed_point(const ReturnMap& map, const Vec9& z0, int max_iter, double tol, double h) {
  FixedPointResult res;
  Vec9 z = z0;
  auto jac = [&](const Vec9& at, Mat9& J) -> bool {
    for (int i = 0; i < 9; ++i) {
      Vec9 zp = at, zm = at;
      zp[i] += h;
      zm[i] -= h;
      const auto fp = map(zp), fm = map(zm);
      if (!fp || !fm) return false;
      J.col(i) = (*fp - *fm) / (2.0 * h);
    }
    return true;
  };
  for (int it = 0; it <= max_iter; ++it) {
    const auto pz = map(z, &res.step);
    if (!pz) {
      res.message = fmt::format("the step from the iterate failed at Newton iteration {}", it);
      return res;
    }
    const Vec9 F = *pz - z;
    res.residual = F.norm();
    res.iterations = it;
    res.z = z;
    if (res.residual < tol) {
      res.converged = true;
      break;
    }
    if (it == max_iter) break;
    Mat9 J;
    if (!jac(z, J)) {
      res.message = "a finite-difference step failed";
      return res;
    }
    // Damped Newton: the slow (zero-dynamics) direction has an eigenvalue near
    // 1, where a full step can jump to another gait or to a fall; halve the step
    // until the residual decreases.
    const Vec9 dz = (J - Mat9::Identity()).fullPivLu().solve(F);
    double alpha = 1.0;
    bool accepted = false;
    for (int k = 0; k < 30 && !accepted; ++k, alpha *= 0.5) {
      const Vec9 zt = z - alpha * dz;
      const auto pt = map(zt);
      if (pt && (*pt - zt).norm() < res.residual) {
        z = zt;
        accepted = true;
      }
    }
    if (!accepted) {
      res.message = fmt::format("no Newton step decreased |P(z) - z| at iteration {}", it);
      break;
    }
  }
  if (!res.converged) {
    res.message =
        fmt::format("Newton did not converge: |P(z) - z| = {:.3g} after {} iterations", res.residual, res.iterations);
  }
  if (!jac(res.z, res.jacobian)) {
    res.message += "; Jacobian at the fixed point failed";
    res.converged = false;
    return res;
  }
  Eigen::EigenSolver<Mat9> es(res.jacobian);
  res.eigenvalues = es.eigenvalues();
  res.spectral_radius = res.eigenvalues.cwiseAbs().maxCoeff();
  return res;
}

}  // namespace biped
