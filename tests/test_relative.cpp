// Verification of the relative (joint) coordinates (docs/MODEL.md §3, §8 relabel):
// the maps T, S, E, the unactuated ankle row, the relative dynamics against
// the absolute model, and the leg-exchange relabelling.
//
// Tolerances are about 10x the largest error observed with the seeds below;
// the observed values are printed ("[ residual ]") and recorded as properties.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <numbers>
#include <random>
#include <sstream>
#include <string>

#include "biped/model/model.hpp"
#include "biped/model/relative.hpp"

#include "support.hpp"

namespace biped {
namespace {

using namespace test_support;

// ---------------------------------------------------------------------------
TEST(Relative, TransformMatricesAreConsistent) {
  const Mat5& T = T_matrix();
  const Mat5& S = S_matrix();
  const Mat54& E = E_matrix();
  // Integer matrices: the products are exact.
  report("max |T S - I|", max_abs(T * S - Mat5::Identity()));
  report("max |S T - I|", max_abs(S * T - Mat5::Identity()));
  report("max |E - T.rows(1..4)^T|", max_abs(E - T.bottomRows<4>().transpose()));
  EXPECT_EQ(max_abs(T * S - Mat5::Identity()), 0.0);
  EXPECT_EQ(max_abs(S * T - Mat5::Identity()), 0.0);
  EXPECT_EQ(max_abs(E - T.bottomRows<4>().transpose()), 0.0);

  // The definitions of docs/MODEL.md §3, written out.
  std::mt19937 rng(1u);
  for (int n = 0; n < 100; ++n) {
    const Vec5 th = uniform_vec<5>(rng, -kPi, kPi);
    const Vec5 q = to_relative(th);
    EXPECT_DOUBLE_EQ(q[0], th[0]);
    EXPECT_DOUBLE_EQ(q[1], th[0] - th[1]);
    EXPECT_DOUBLE_EQ(q[2], th[1] - th[2]);
    EXPECT_DOUBLE_EQ(q[3], th[2] + th[3]);  // the paper's theta3 - theta4 is a typo
    EXPECT_DOUBLE_EQ(q[4], th[3] - th[4]);
    EXPECT_LT((to_absolute(q) - th).cwiseAbs().maxCoeff(), 1e-14);
  }
  // E as printed in the paper.
  Mat54 Epaper;
  Epaper << 1, 0, 0, 0, -1, 1, 0, 0, 0, -1, 1, 0, 0, 0, 1, 1, 0, 0, 0, -1;
  EXPECT_EQ(max_abs(E - Epaper), 0.0);
}

// tau_q = S^T E u = [0, u]: the ankle row is exactly unactuated.
TEST(Relative, JointTorquesLeaveAnkleUnactuated) {
  std::mt19937 rng(2u);
  double row0 = 0.0, rows14 = 0.0;
  for (int n = 0; n < 10000; ++n) {
    const Vec4 u = uniform_vec<4>(rng, -200.0, 200.0);
    const Vec5 tau_theta = E_matrix() * u;
    const Vec5 tau_q = torque_to_relative(tau_theta);
    row0 = std::max(row0, std::abs(tau_q[0]));
    rows14 = std::max(rows14, (tau_q.tail<4>() - u).cwiseAbs().maxCoeff());
    // and back
    EXPECT_LT((torque_to_absolute(tau_q) - tau_theta).cwiseAbs().maxCoeff(), 1e-12);
  }
  report("max |tau_q,0| for |u| <= 200 N m", row0);
  report("max |tau_q,1..4 - u|", rows14);
  EXPECT_LT(row0, 1e-12);
  EXPECT_LT(rows14, 1e-12);
}

// q_dd from the relative model equals T theta_dd from the absolute model,
// with tau_theta = T^T tau_q (virtual work: tau_q . dq = tau_theta . dtheta).
TEST(Relative, ForwardDynamicsMatchesAbsoluteModel) {
  const Model& model = paper_model();
  std::mt19937 rng(3u);
  double err = 0.0;
  for (int n = 0; n < 5000; ++n) {
    const Vec5 q = uniform_vec<5>(rng, -kPi, kPi);
    const Vec5 dq = uniform_vec<5>(rng, -3.0, 3.0);
    Vec5 tau_q = uniform_vec<5>(rng, -100.0, 100.0);
    if (n % 2 == 0) tau_q[0] = 0.0;  // the physical case, and the general one
    const Vec5 qdd = relative_forward_dynamics(model, q, dq, tau_q);
    const Vec5 thdd = model.forward_dynamics(to_absolute(q), to_absolute(dq), torque_to_absolute(tau_q));
    const double scale = std::max(1.0, thdd.cwiseAbs().maxCoeff());
    err = std::max(err, (S_matrix() * qdd - thdd).cwiseAbs().maxCoeff() / scale);
  }
  report("max |S q_dd - theta_dd| / max|theta_dd|", err);
  EXPECT_LT(err, 1e-12);
}

// to_relative is a structured product; compare it with the dense S^T H S, S^T B, S^T G.
TEST(Relative, ToRelativeEqualsDenseProducts) {
  const Model& model = paper_model();
  const Mat5& S = S_matrix();
  std::mt19937 rng(7u);
  double err = 0.0;
  for (int n = 0; n < 2000; ++n) {
    const Vec5 th = uniform_vec<5>(rng, -kPi, kPi);
    const Vec5 dth = uniform_vec<5>(rng, -3.0, 3.0);
    const Dynamics d = model.dynamics(th, dth);
    RelativeDynamics r;
    to_relative(d, r);
    const Mat5 Hq = S.transpose() * d.H * S;
    err = std::max(err, max_abs(r.H - Hq) / max_abs(Hq));
    err = std::max(err, (r.B - S.transpose() * d.B).cwiseAbs().maxCoeff() / std::max(1.0, d.B.cwiseAbs().maxCoeff()));
    err = std::max(err, (r.G - S.transpose() * d.G).cwiseAbs().maxCoeff() / std::max(1.0, d.G.cwiseAbs().maxCoeff()));
    // relative_dynamics evaluates the same thing from (q, dq)
    const RelativeDynamics r2 = relative_dynamics(model, to_relative(th), to_relative(dth));
    err = std::max(err, max_abs(r2.H - Hq) / max_abs(Hq));
  }
  report("max |to_relative - dense S^T (H S, B, G)| (relative)", err);
  EXPECT_LT(err, 1e-14);
}

// H_q, G_q from energy, independently of S^T H S: 1/2 dq^T H_q dq is the kinetic
// energy and G_q the gradient of V(S q).
TEST(Relative, RelativeDynamicsFromEnergy) {
  const Model& model = paper_model();
  std::mt19937 rng(4u);
  const double eps = 1e-6;
  double ke_err = 0.0, g_err = 0.0, sym = 0.0;
  for (int n = 0; n < 1000; ++n) {
    const Vec5 q = uniform_vec<5>(rng, -kPi, kPi);
    const Vec5 dq = uniform_vec<5>(rng, -3.0, 3.0);
    const RelativeDynamics r = relative_dynamics(model, q, dq);
    const double K = model.kinetic_energy(to_absolute(q), to_absolute(dq));
    ke_err = std::max(ke_err, std::abs(0.5 * dq.dot(r.H * dq) - K) / std::max(1.0, K));
    sym = std::max(sym, max_abs(r.H - r.H.transpose()));
    Vec5 fd;
    for (int k = 0; k < 5; ++k) {
      Vec5 qp = q, qm = q;
      qp[k] += eps;
      qm[k] -= eps;
      fd[k] = (model.potential_energy(to_absolute(qp)) - model.potential_energy(to_absolute(qm))) / (2.0 * eps);
    }
    g_err = std::max(g_err, (r.G - fd).cwiseAbs().maxCoeff());
    EXPECT_EQ(r.H.llt().info(), Eigen::Success);
  }
  report("max |1/2 dq^T H_q dq - K| / K", ke_err);
  report("max |G_q - FD grad_q V| (N m)", g_err);
  report("max |H_q - H_q^T|", sym);
  EXPECT_LT(ke_err, 5e-14);
  EXPECT_LT(g_err, 5e-7);
  EXPECT_LT(sym, 4e-14);
}

// ---------------------------------------------------------------------------
TEST(Relative, RelabelIsAnInvolution) {
  const Mat5& R = relabel_matrix_absolute();
  const Mat5& Rq = relabel_matrix_relative();
  report("max |R R - I|", max_abs(R * R - Mat5::Identity()));
  report("max |Rq Rq - I|", max_abs(Rq * Rq - Mat5::Identity()));
  EXPECT_EQ(max_abs(R * R - Mat5::Identity()), 0.0);
  EXPECT_EQ(max_abs(Rq * Rq - Mat5::Identity()), 0.0);

  // docs/MODEL.md §8, written out.
  Mat5 Rspec = Mat5::Zero();
  Rspec(0, 4) = -1;
  Rspec(1, 3) = -1;
  Rspec(2, 2) = 1;
  Rspec(3, 1) = -1;
  Rspec(4, 0) = -1;
  EXPECT_EQ(max_abs(R - Rspec), 0.0);
  Mat5 Rqspec;
  Rqspec << 1, -1, -1, -1, 1,  // q0+ = q0 - q1 - q2 - q3 + q4
      0, 0, 0, 0, 1,           // q1+ = q4
      0, 0, 0, -1, 0,          // q2+ = -q3
      0, 0, -1, 0, 0,          // q3+ = -q2
      0, 1, 0, 0, 0;           // q4+ = q1
  report("max |Rq - docs/MODEL.md 8|", max_abs(Rq - Rqspec));
  EXPECT_EQ(max_abs(Rq - Rqspec), 0.0);

  std::mt19937 rng(5u);
  for (int n = 0; n < 100; ++n) {
    const Vec5 th = uniform_vec<5>(rng, -kPi, kPi);
    EXPECT_LT((R * (R * th) - th).cwiseAbs().maxCoeff(), 1e-15);
    const Vec5 q = to_relative(th);
    EXPECT_LT((Rq * (Rq * q) - q).cwiseAbs().maxCoeff(), 1e-14);
    // relabel commutes with the coordinate change
    EXPECT_LT((Rq * q - to_relative(R * th)).cwiseAbs().maxCoeff(), 1e-14);
  }
}

// Relabelling exchanges the legs: seen from the old swing foot (the new
// origin), every point keeps its place and the old stance foot sits at
// -(old swing foot). Holds because both legs have the same parameters.
TEST(Relative, RelabelSwapsTheLegsGeometrically) {
  const Model& model = paper_model();
  const Mat5& R = relabel_matrix_absolute();
  std::mt19937 rng(6u);
  double geo = 0.0, dyn = 0.0;
  for (int n = 0; n < 1000; ++n) {
    const Vec5 th = uniform_vec<5>(rng, -kPi, kPi);
    const Vec5 thp = R * th;
    const Vec2 foot = model.position(Point::SwingFoot, th);
    // in the new frame (origin at the old swing foot) the hip is at hip - foot
    geo = std::max(geo,
                   (model.position(Point::Hip, thp) - (model.position(Point::Hip, th) - foot)).cwiseAbs().maxCoeff());
    geo = std::max(geo, (model.position(Point::SwingFoot, thp) + foot).cwiseAbs().maxCoeff());
    geo = std::max(
        geo,
        (model.position(Point::TorsoTop, thp) - (model.position(Point::TorsoTop, th) - foot)).cwiseAbs().maxCoeff());
    // heights are now measured from the old swing foot: V+ = V - M g y_foot
    dyn = std::max(dyn,
                   std::abs(model.potential_energy(thp) -
                            (model.potential_energy(th) - model.total_mass() * model.params().gravity_mps2 * foot[1])));
  }
  report("max geometric error after relabel (m)", geo);
  report("max |V(R th) - (V(th) - M g y_foot)| (J)", dyn);
  EXPECT_LT(geo, 2e-15);
  EXPECT_LT(dyn, 1e-12);
}

}  // namespace
}  // namespace biped
