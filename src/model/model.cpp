#include "biped/model/model.hpp"
#include "biped/model/dynamics_kernel.hpp"
#include "biped/model/kinematics_kernel.hpp"
#include "biped/numerics/fast_math.hpp"
#include "biped/numerics/spd_solve.hpp"

#include <cmath>
#include <fmt/format.h>

namespace biped {
using dynamics_kernel::kPairs;

Trig Trig::of(const Vec5& theta) {
  Trig t;
  sincos_in_place(theta.data(), t.s.data(), t.c.data(), 5);
  return t;
}

Model::Inertial Model::Inertial::plus_scaled(const Inertial& d, double w) const {
  Inertial r;
  r.total_mass = total_mass + w * d.total_mass;
  for (int i = 0; i < 5; ++i) {
    r.mu[i] = mu[i] + w * d.mu[i];
    r.h_diag[i] = h_diag[i] + w * d.h_diag[i];
  }
  for (int k = 0; k < 8; ++k) r.coupling[k] = coupling[k] + w * d.coupling[k];
  r.rotor = rotor + w * d.rotor;
  return r;
}

Model::Inertial Model::inertial_of(const ModelParams& p) {
  const auto& L = p.link;
  double m[5], l[5], a[5];
  for (int i = 0; i < 5; ++i) {
    m[i] = L[i].mass_kg;
    l[i] = L[i].length_m;
  }
  a[0] = L[0].com_m;
  a[1] = L[1].com_m;
  a[2] = L[2].com_m;
  a[3] = l[3] - L[3].com_m;
  a[4] = l[4] - L[4].com_m;
  Inertial k;
  k.total_mass = m[0] + m[1] + m[2] + m[3] + m[4];
  // Mass carried beyond each link along the chain (stance foot -> hip -> {torso, swing leg}).
  const double beyond[5] = {m[1] + m[2] + m[3] + m[4], m[2] + m[3] + m[4], 0.0, m[4], 0.0};
  for (int i = 0; i < 5; ++i) {
    k.mu[i] = m[i] * a[i] + l[i] * beyond[i];
    k.h_diag[i] = L[i].inertia_kgm2 + m[i] * a[i] * a[i] + l[i] * l[i] * beyond[i];
  }
  // The rotors' 1/2 J N^2 sum_j dq_j^2 is 1/2 dtheta^T (J N^2 R) dtheta with R =
  // sum_j e_j e_j^T (docs/MODEL.md §2): diagonal (1, 2, 2, 2, 1) here, the
  // couplings in the kernel. Adding +0.0 leaves a rigid-link model's bits alone.
  k.rotor = p.rotor.reflected_kgm2();
  for (int i = 0; i < 5; ++i) k.h_diag[i] += dynamics_kernel::kRotorDiagonal[i] * k.rotor;
  for (int c = 0; c < 8; ++c) k.coupling[c] = l[kPairs[c].i] * k.mu[kPairs[c].j];
  return k;
}

Model::Model(const ModelParams& params) : p_(params) {
  const auto problems = p_.problems("model.");
  if (!problems.empty()) {
    std::string msg = "invalid model parameters:";
    for (const auto& pr : problems) msg += "\n  " + pr;
    throw InvalidModel(msg);
  }
  const auto& L = p_.link;
  a_[0] = L[0].com_m;
  a_[1] = L[1].com_m;
  a_[2] = L[2].com_m;
  a_[3] = L[3].length_m - L[3].com_m;
  a_[4] = L[4].length_m - L[4].com_m;
  k_ = inertial_of(p_);
}

void Model::dynamics(const Trig& t, const Vec5& dth, Dynamics& out) const {
  dynamics_with(k_, p_.gravity_mps2, t, dth, out);
}

void Model::dynamics_with(const Inertial& k, double g, const Trig& t, const Vec5& dth, Dynamics& out) {
  dynamics_kernel::fill_dynamics(k, g, dynamics_kernel::state_products<double>(t.s, t.c, dth), out);
}

void Model::dynamics_with(const Inertial& ka, double ga, Dynamics& a, const Inertial& kb, double gb, Dynamics& b,
                          const Trig& t, const Vec5& dth) {
  const auto sp = dynamics_kernel::state_products<double>(t.s, t.c, dth);
  dynamics_kernel::fill_dynamics(ka, ga, sp, a);
  dynamics_kernel::fill_dynamics(kb, gb, sp, b);
}

Dynamics Model::dynamics(const Vec5& theta, const Vec5& dtheta) const {
  Dynamics d;
  dynamics(Trig::of(theta), dtheta, d);
  return d;
}

Mat5 Model::mass_matrix(const Vec5& theta) const { return dynamics(theta, Vec5::Zero()).H; }
Vec5 Model::bias(const Vec5& theta, const Vec5& dtheta) const { return dynamics(theta, dtheta).B; }
Vec5 Model::gravity(const Vec5& theta) const { return dynamics(theta, Vec5::Zero()).G; }

Vec5 Model::forward_dynamics(const Vec5& theta, const Vec5& dtheta, const Vec5& tau) const {
  const Dynamics d = dynamics(theta, dtheta);
  return solve_spd(d.H, tau - d.B - d.G);
}

double Model::kinetic_energy(const Vec5& theta, const Vec5& dtheta) const {
  return 0.5 * dtheta.dot(mass_matrix(theta) * dtheta);
}

double Model::potential_energy(const Vec5& theta) const {
  double v = 0.0;
  for (int i = 0; i < 5; ++i) v += k_.mu[i] * kLinkUp[i] * std::cos(theta[i]);
  return p_.gravity_mps2 * v;
}

Vec5 Model::point_coefficients(Point p) const {
  const auto& L = p_.link;
  const double l0 = L[0].length_m, l1 = L[1].length_m, l2 = L[2].length_m, l3 = L[3].length_m, l4 = L[4].length_m;
  Vec5 c = Vec5::Zero();
  switch (p) {
    case Point::StanceFoot: break;
    case Point::StanceKnee: c << l0, 0, 0, 0, 0; break;
    case Point::Hip: c << l0, l1, 0, 0, 0; break;
    case Point::TorsoTop: c << l0, l1, l2, 0, 0; break;
    case Point::SwingKnee: c << l0, l1, 0, l3, 0; break;
    case Point::SwingFoot: c << l0, l1, 0, l3, l4; break;
    case Point::Com:
      for (int i = 0; i < 5; ++i) c[i] = k_.mu[i] / k_.total_mass;
      break;
  }
  return c;
}

Vec5 Model::link_com_coefficients(int i) const {
  if (i < 0 || i > 4) throw std::out_of_range(fmt::format("link index must be 0..4, got {}", i));
  Vec5 c = Vec5::Zero();
  const auto& L = p_.link;
  if (i <= 2) {
    for (int k = 0; k < i; ++k) c[k] = L[k].length_m;
  } else {
    c[0] = L[0].length_m;
    c[1] = L[1].length_m;
    if (i == 4) c[3] = L[3].length_m;
  }
  c[i] = a_[i];
  return c;
}

Vec2 Model::position_from(const Vec5& coef, const Trig& t) {
  double r[2];
  kinematics_kernel::position(coef, t.s, t.c, r);
  return {r[0], r[1]};
}

Mat25 Model::jacobian_from(const Vec5& coef, const Trig& t) {
  double j[2][5];
  kinematics_kernel::jacobian(coef, t.s, t.c, j);
  Mat25 J;
  for (int i = 0; i < 5; ++i) {
    J(0, i) = j[0][i];
    J(1, i) = j[1][i];
  }
  return J;
}

Vec2 Model::jdot_v_from(const Vec5& coef, const Trig& t, const Vec5& dth) {
  double r[2];
  kinematics_kernel::jdot_v(coef, t.s, t.c, dth, r);
  return {r[0], r[1]};
}

Vec2 Model::position(Point p, const Vec5& theta) const { return position_from(point_coefficients(p), Trig::of(theta)); }
Mat25 Model::jacobian(Point p, const Vec5& theta) const {
  return jacobian_from(point_coefficients(p), Trig::of(theta));
}
Vec2 Model::jacobian_dot_times_velocity(Point p, const Vec5& theta, const Vec5& dtheta) const {
  return jdot_v_from(point_coefficients(p), Trig::of(theta), dtheta);
}
Vec2 Model::link_com_position(int i, const Vec5& theta) const {
  return position_from(link_com_coefficients(i), Trig::of(theta));
}
Mat25 Model::link_com_jacobian(int i, const Vec5& theta) const {
  return jacobian_from(link_com_coefficients(i), Trig::of(theta));
}

}  // namespace biped
