#include "biped/model/contact_lcp.hpp"

#include <Eigen/LU>
#include <cmath>
#include <fmt/format.h>

namespace biped {

Vec2 onto_cone(const Vec2& f, double mu) {
  Vec2 g(f[0], std::max(f[1], 0.0));
  if (f[1] < -kForceZero_N) return f;
  const double lim = mu * g[1];
  if (std::abs(g[0]) > lim && std::abs(g[0]) <= lim + kForceZero_N) g[0] = std::copysign(lim, g[0]);
  // On the edge to the ratio's rounding too (sim/contact.hpp tests |F_x| / F_y > mu).
  while (g[1] > 0.0 && std::abs(g[0]) <= lim + kForceZero_N && std::abs(g[0]) / g[1] > mu)
    g[0] = std::nextafter(g[0], 0.0);
  return g;
}

const char* to_string(FootMode m) {
  switch (m) {
    case FootMode::Air: return "air";
    case FootMode::Stick: return "stick";
    case FootMode::SlideForward: return "slide_forward";
    case FootMode::SlideBack: return "slide_back";
  }
  return "?";
}

namespace {

using Mat7 = Eigen::Matrix<double, 7, 7>;
// The system of a mode pair: 7 + at most 2 + 2 unknowns, sized on the stack (no heap
// in the phase's evaluation).
constexpr int kMaxUnknowns = 11;
using MatK = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxUnknowns, kMaxUnknowns>;
using VecK = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxUnknowns, 1>;
using Mat27 = Eigen::Matrix<double, 2, 7>;

int slide_dir(FootMode m) { return m == FootMode::SlideForward ? 1 : m == FootMode::SlideBack ? -1 : 0; }
int unknowns(FootMode m) { return m == FootMode::Stick ? 2 : m == FootMode::Air ? 0 : 1; }

struct Frame {
  Mat7 De = Mat7::Zero();
  Vec7 h = Vec7::Zero();  // h_e (continuous only)
  Mat27 A[2];             // rear, front
  Vec2 Adot_qd[2];        // the feet's Jdot q_e_d
  Vec7 qd = Vec7::Zero();
};

Frame frame(const Model& m, const FloatingState& x, bool with_bias) {
  Frame f;
  const double M = m.total_mass();
  const Mat5 H = m.mass_matrix(x.theta);
  const Mat25 Jc = m.jacobian(Point::Com, x.theta);
  f.De.topLeftCorner<5, 5>() = H;
  f.De.topRightCorner<5, 2>() = M * Jc.transpose();
  f.De.bottomLeftCorner<2, 5>() = M * Jc;
  f.De.bottomRightCorner<2, 2>() = M * Mat2::Identity();
  f.A[0].setZero();
  f.A[0].rightCols<2>() = Mat2::Identity();
  f.A[1].leftCols<5>() = m.jacobian(Point::SwingFoot, x.theta);
  f.A[1].rightCols<2>() = Mat2::Identity();
  f.qd.head<5>() = x.dtheta;
  f.qd.tail<2>() = x.rear_velocity;
  f.Adot_qd[0].setZero();
  f.Adot_qd[1] = m.jacobian_dot_times_velocity(Point::SwingFoot, x.theta, x.dtheta);
  if (with_bias) {
    const Dynamics d = m.dynamics(x.theta, x.dtheta);
    f.h.head<5>() = d.B + d.G;
    f.h.tail<2>() =
        M * (m.jacobian_dot_times_velocity(Point::Com, x.theta, x.dtheta) + Vec2(0.0, m.params().gravity_mps2));
  }
  return f;
}

// Assembles and solves  De z - W lambda = r,  C z = c  for the modes; fills each
// foot's force from lambda. impact: z = q_e_d+, r = De q_e_d-, c = 0;
// continuous: z = q_e_dd, r = [tau; 0] - h_e, c = -Adot q_e_d on the constrained rows.
ContactSolution solve_modes(const Frame& f, const FootMode modes[2], const Vec7& r, bool impact, double mu) {
  const int n = 7 + unknowns(modes[0]) + unknowns(modes[1]);
  MatK K = MatK::Zero(n, n);
  VecK rhs = VecK::Zero(n);
  K.topLeftCorner<7, 7>() = f.De;
  rhs.head<7>() = r;
  int row = 7;
  for (int k = 0; k < 2; ++k) {
    const Mat27& A = f.A[k];
    if (modes[k] == FootMode::Stick) {
      K.block(0, row, 7, 2) = -A.transpose();
      K.block(row, 0, 2, 7) = A;
      if (!impact) rhs.segment<2>(row) = -f.Adot_qd[k];
      row += 2;
    } else if (modes[k] != FootMode::Air) {
      const int s = slide_dir(modes[k]);
      K.block(0, row, 7, 1) = -(A.row(1) - mu * s * A.row(0)).transpose();
      K.block(row, 0, 1, 7) = A.row(1);
      if (!impact) rhs[row] = -f.Adot_qd[k][1];
      row += 1;
    }
  }
  ContactSolution out;
  const Eigen::FullPivLU<MatK> lu(K);
  if (!lu.isInvertible()) return out;
  const VecK z = lu.solve(rhs);
  out.solvable = true;
  out.solution = z.head<7>();
  row = 7;
  FootResult* feet[2] = {&out.rear, &out.front};
  for (int k = 0; k < 2; ++k) {
    FootResult& fr = *feet[k];
    fr.mode = modes[k];
    if (modes[k] == FootMode::Stick) {
      fr.force = z.segment<2>(row);
      row += 2;
    } else if (modes[k] != FootMode::Air) {
      fr.force = Vec2(-mu * slide_dir(modes[k]) * z[row], z[row]);
      row += 1;
    }
    if (impact) {
      fr.velocity = f.A[k] * out.solution;
    } else {
      fr.velocity = f.A[k] * f.qd;
      fr.acceleration = f.A[k] * out.solution + f.Adot_qd[k];
    }
  }
  return out;
}

// The consistency conditions of the header for one foot; "" when it holds.
std::string foot_problem(const char* name, const FootResult& fr, bool on_ground, bool impact, double mu,
                         double rest_tol) {
  const Vec2& F = fr.force;
  // Rounding: a force (impulse) this small is zero: 1e-9 N, 1e-12 N s (their sums
  // over a step are far below the robot's resolution).
  const double zero = impact ? kImpulseZero_Ns : kForceZero_N;
  switch (fr.mode) {
    case FootMode::Stick:
      if (!impact && (std::abs(fr.velocity[0]) > rest_tol || std::abs(fr.velocity[1]) > rest_tol))
        return fmt::format("{} stuck: it is moving", name);
      if (F[1] < -zero) return fmt::format("{} stuck: it would be pulled (F_y = {:.4g})", name, F[1]);
      if (std::abs(F[0]) > mu * F[1] + zero)
        return fmt::format("{} stuck: outside the cone (|F_x|/F_y = {:.4g} > {})", name, std::abs(F[0]) / F[1], mu);
      return "";
    case FootMode::Air:
      if (!on_ground) return "";
      if (impact ? fr.velocity[1] < 0.0
                 : (fr.velocity[1] < -rest_tol || (std::abs(fr.velocity[1]) <= rest_tol && fr.acceleration[1] < 0.0)))
        return fmt::format("{} free: it would go into the ground", name);
      return "";
    default: {
      const int s = slide_dir(fr.mode);
      if (!impact && std::abs(fr.velocity[1]) > rest_tol)
        return fmt::format("{} sliding: it is leaving the ground", name);
      if (F[1] < -zero) return fmt::format("{} sliding: it would be pulled (F_n = {:.4g})", name, F[1]);
      const double v = s * fr.velocity[0];
      const bool ok = impact ? v >= 0.0 : (v > rest_tol || (std::abs(v) <= rest_tol && s * fr.acceleration[0] >= 0.0));
      if (!ok) return fmt::format("{} sliding {}: friction would reverse it", name, s > 0 ? "forward" : "back");
      return "";
    }
  }
}

constexpr FootMode kOrder[4] = {FootMode::Stick, FootMode::SlideForward, FootMode::SlideBack, FootMode::Air};

ContactSolution check(ContactSolution sol, const bool ground[2], bool impact, double mu, double rest_tol) {
  // A force beyond any the robot can bear (1e6 N, an impulse of 1e4 N s) is the
  // near-singular system of Painleve's case, not a contact force.
  const double huge = impact ? 1e4 : 1e6;
  if (sol.solvable && (!sol.solution.allFinite() || sol.rear.force.cwiseAbs().maxCoeff() > huge ||
                       sol.front.force.cwiseAbs().maxCoeff() > huge))
    sol.solvable = false;
  if (!sol.solvable) {
    sol.problem = "singular or nearly (Painleve's case)";
    return sol;
  }
  std::string p = foot_problem("rear", sol.rear, ground[0], impact, mu, rest_tol);
  if (p.empty()) p = foot_problem("front", sol.front, ground[1], impact, mu, rest_tol);
  sol.problem = p;
  sol.consistent = p.empty();
  return sol;
}

template <class Solve>
ContactLcp enumerate(const LcpFeet& feet, Solve&& solve) {
  ContactLcp lcp;
  const auto allowed = [&](int k, FootMode m) {
    if (feet.exclude[k] && m == feet.excluded[k] && m != FootMode::Air) return false;
    return feet.on_ground[k] ? (m != FootMode::Air || feet.may_lift[k]) : m == FootMode::Air;
  };
  for (FootMode a : kOrder) {
    if (!allowed(0, a)) continue;
    for (FootMode b : kOrder) {
      if (!allowed(1, b)) continue;
      const ContactSolution sol = solve(a, b);
      if (sol.consistent) {
        if (lcp.consistent_modes++ == 0) lcp.chosen = sol;
      } else {
        lcp.problems +=
            fmt::format("{}{}/{}: {}", lcp.problems.empty() ? "" : "; ", to_string(a), to_string(b), sol.problem);
      }
    }
  }
  if (lcp.consistent_modes > 0) lcp.problems.clear();
  return lcp;
}

}  // namespace

ContactSolution contact_dynamics(const Model& m, const FloatingState& x, const Vec5& tau_theta, FootMode rear,
                                 FootMode front, double mu, const Vec2& base_force) {
  const Frame f = frame(m, x, true);
  Vec7 r = -f.h;
  r.head<5>() += tau_theta;
  r.tail<2>() += base_force;
  const FootMode modes[2] = {rear, front};
  const bool ground[2] = {rear != FootMode::Air, front != FootMode::Air};
  return check(solve_modes(f, modes, r, false, mu), ground, false, mu, 1e-8);
}

ContactSolution contact_impact(const Model& m, const FloatingState& x, FootMode rear, FootMode front, double mu) {
  const Frame f = frame(m, x, false);
  const FootMode modes[2] = {rear, front};
  const bool ground[2] = {rear != FootMode::Air, front != FootMode::Air};
  ContactSolution sol = check(solve_modes(f, modes, f.De * f.qd, true, mu), ground, true, mu, 0.0);
  sol.ke_before_J = 0.5 * f.qd.dot(f.De * f.qd);
  sol.ke_after_J = 0.5 * sol.solution.dot(f.De * sol.solution);
  return sol;
}

ContactLcp contact_impact_lcp(const Model& m, const FloatingState& x, double mu, const LcpFeet& feet) {
  const bool ground[2] = {feet.on_ground[0], feet.on_ground[1]};
  const Frame f = frame(m, x, false);
  const double ke0 = 0.5 * f.qd.dot(f.De * f.qd);
  return enumerate(feet, [&](FootMode a, FootMode b) {
    const FootMode modes[2] = {a, b};
    ContactSolution sol = check(solve_modes(f, modes, f.De * f.qd, true, mu), ground, true, mu, 0.0);
    sol.ke_before_J = ke0;
    sol.ke_after_J = 0.5 * sol.solution.dot(f.De * sol.solution);
    return sol;
  });
}

ContactLcp contact_dynamics_lcp(const Model& m, const FloatingState& x, const Vec5& tau_theta, double mu,
                                const LcpFeet& feet, double rest_tol_mps, const Vec2& base_force) {
  const bool ground[2] = {feet.on_ground[0], feet.on_ground[1]};
  const Frame f = frame(m, x, true);
  Vec7 r = -f.h;
  r.head<5>() += tau_theta;
  r.tail<2>() += base_force;
  return enumerate(feet, [&](FootMode a, FootMode b) {
    const FootMode modes[2] = {a, b};
    return check(solve_modes(f, modes, r, false, mu), ground, false, mu, rest_tol_mps);
  });
}

}  // namespace biped
