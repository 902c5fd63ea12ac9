// The dynamics linearised by automatic differentiation (model/linearize.hpp)
// against central differences of relative_forward_dynamics, on both RABBITs and
// the paper's robot (rotors included), and at the upright equilibrium, where A's
// eigenvalues come in pairs +-lambda (no damping: the spectrum of an undamped
// mechanical system is symmetric) and the unactuated ankle leaves one unstable.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "biped/model/linearize.hpp"
#include "biped/model/relative.hpp"

namespace biped {
namespace {

Vec5 qdd_of(const Model& m, const Vec5& q, const Vec5& dq, const Vec4& u) {
  Vec5 tq;
  tq << 0.0, u;
  return relative_forward_dynamics(m, q, dq, tq);
}

ModelParams with_rotors(ModelParams p) {
  p.rotor.inertia_kgm2 = 3.32e-4;
  p.rotor.gear_ratio = 50.0;
  return p;
}

TEST(Linearize, MatchesCentralDifferencesOnEveryPreset) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-0.6, 0.6), rate(-2.0, 2.0), torque(-40.0, 40.0);
  double worst = 0.0;
  for (const ModelParams& p : {ModelParams::paper(), ModelParams::rabbit(), with_rotors(ModelParams::rabbit_book())}) {
    const Model m(p);
    for (int trial = 0; trial < 20; ++trial) {
      Vec5 q, dq;
      Vec4 u;
      for (int i = 0; i < 5; ++i) q[i] = angle(rng), dq[i] = rate(rng);
      for (int j = 0; j < 4; ++j) u[j] = torque(rng);
      q[1] = std::abs(q[1]);  // knees bent
      q[4] = std::abs(q[4]);
      const Linearization l = linearize(m, q, dq, u);
      EXPECT_LT((l.ddq - qdd_of(m, q, dq, u)).norm(), 1e-10 * (1.0 + l.ddq.norm()));
      for (int k = 0; k < 14; ++k) {
        const double h = k < 10 ? 1e-6 : 1e-4;
        Vec5 qp = q, qm = q, dqp = dq, dqm = dq;
        Vec4 up = u, um = u;
        if (k < 5)
          qp[k] += h, qm[k] -= h;
        else if (k < 10)
          dqp[k - 5] += h, dqm[k - 5] -= h;
        else
          up[k - 10] += h, um[k - 10] -= h;
        const Vec5 fd = (qdd_of(m, qp, dqp, up) - qdd_of(m, qm, dqm, um)) / (2.0 * h);
        const Vec5 ad = k < 10 ? Vec5(l.A.block<5, 1>(5, k)) : Vec5(l.B.block<5, 1>(5, k - 10));
        const double err = (fd - ad).norm() / (1.0 + ad.norm());
        worst = std::max(worst, err);
        EXPECT_LT(err, 1e-6) << "column " << k;
      }
      // The first half: q_dot = dq.
      const Eigen::Matrix<double, 5, 5> top_left = l.A.topLeftCorner(5, 5), top_right = l.A.topRightCorner(5, 5);
      const Eigen::Matrix<double, 5, 4> b_top = l.B.topRows(5);
      EXPECT_TRUE(top_left.isZero(0.0));
      EXPECT_TRUE(top_right.isIdentity(0.0));
      EXPECT_TRUE(b_top.isZero(0.0));
    }
  }
  RecordProperty("worst_relative_error_vs_central_differences", std::to_string(worst));
}

TEST(Linearize, UprightEquilibriumHasPairedEigenvaluesAndAnUnstableAnkle) {
  const Model m(ModelParams::paper());
  const Linearization l = linearize(m, Vec5::Zero(), Vec5::Zero(), Vec4::Zero());
  EXPECT_LT(l.ddq.norm(), 1e-14);  // upright, no torque: an equilibrium
  // At rest the velocity terms vanish to first order: d q_dd / d dq = 0.
  EXPECT_LT(l.A.bottomRightCorner(5, 5).norm(), 1e-14);
  Eigen::EigenSolver<Eigen::Matrix<double, 10, 10>> es(l.A);
  std::vector<double> re;
  for (int i = 0; i < 10; ++i) re.push_back(es.eigenvalues()[i].real());
  std::sort(re.begin(), re.end());
  for (int i = 0; i < 10; ++i) EXPECT_NEAR(re[static_cast<std::size_t>(i)], -re[static_cast<std::size_t>(9 - i)], 1e-8);
  EXPECT_GT(re.back(), 1.0);  // an inverted pendulum falls: a real eigenvalue > 1 1/s
  // No torque acts on q0, yet the joints' torques accelerate it through H_q's coupling.
  EXPECT_GT(l.B.row(5).norm(), 1e-3);
}

TEST(Linearize, RefusesNonFiniteInput) {
  const Model m(ModelParams::paper());
  Vec5 q = Vec5::Zero();
  q[2] = std::nan("");
  EXPECT_THROW(linearize(m, q, Vec5::Zero(), Vec4::Zero()), std::invalid_argument);
}

}  // namespace
}  // namespace biped
