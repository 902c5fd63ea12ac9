// Verification of the nominal absolute-angle model (docs/MODEL.md §1-2):
// H symmetric positive definite, H from link Jacobians, Christoffel/Coriolis
// structure, gravity as the gradient of the potential, kinematics against
// the paper's eq. 1, and energy conservation under RK4 with 4th-order drift.
//
// Every tolerance is about 10x the largest error observed with the seeds
// below; the observed values are printed ("[ residual ]") and recorded as
// test properties.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "biped/model/model.hpp"
#include "biped/numerics/fast_math.hpp"
#include "biped/numerics/spd_solve.hpp"

#include "support.hpp"

namespace biped {
namespace {

using namespace test_support;

// dH/dtheta_k by central differences.
Mat5 dH_dtheta(const Model& model, const Vec5& theta, int k, double eps) {
  Vec5 tp = theta, tm = theta;
  tp[k] += eps;
  tm[k] -= eps;
  return (model.mass_matrix(tp) - model.mass_matrix(tm)) / (2.0 * eps);
}

// ---------------------------------------------------------------------------
// 1. H symmetric positive definite.
// H = sum m J^T J + diag(I) >= diag(I), so lambda_min(H) >= min_i I_i = 0.033.
TEST(Model, MassMatrixSymmetricPositiveDefinite) {
  const Model& model = paper_model();
  std::mt19937 rng(20240601u);
  double worst_asym = 0.0, min_eig = 1e300, max_cond = 0.0;
  double min_inertia = 1e300;
  for (const auto& l : model.params().link) min_inertia = std::min(min_inertia, l.inertia_kgm2);
  for (int n = 0; n < 5000; ++n) {
    const Vec5 theta = uniform_vec(rng, -kPi, kPi);
    const Mat5 H = model.mass_matrix(theta);
    worst_asym = std::max(worst_asym, max_abs(H - H.transpose()));
    const Eigen::SelfAdjointEigenSolver<Mat5> es(H);
    ASSERT_EQ(es.info(), Eigen::Success);
    const double lo = es.eigenvalues().minCoeff(), hi = es.eigenvalues().maxCoeff();
    min_eig = std::min(min_eig, lo);
    max_cond = std::max(max_cond, hi / lo);
    ASSERT_EQ(H.llt().info(), Eigen::Success) << "Cholesky failed at theta = " << theta.transpose();
    ASSERT_GE(lo, min_inertia * (1.0 - 1e-9)) << "theta = " << theta.transpose();
  }
  report("max|H-H^T|", worst_asym);
  report("min eigenvalue (kg m^2)", min_eig);
  report("max condition number", max_cond);
  EXPECT_EQ(worst_asym, 0.0);  // both halves are assigned the same value
  EXPECT_GE(min_eig, min_inertia * (1.0 - 1e-9));
}

// Closed-form constants of docs/MODEL.md §2, recomputed from the table.
// The unrolled L D L^T solve used by every forward dynamics (spd_solve.hpp)
// against Eigen's LLT, on mass matrices over the joint space and on random SPD
// matrices with condition numbers up to ~1e8; non-SPD input gives NaN.
TEST(Model, UnrolledSpdSolveMatchesEigenLlt) {
  std::mt19937 rng(4242u);
  double worst = 0.0;
  for (int trial = 0; trial < 2000; ++trial) {
    Mat5 H;
    if (trial % 2 == 0) {
      H = paper_model().mass_matrix(uniform_vec(rng, -kPi, kPi));
    } else {
      const Mat5 Q = Eigen::HouseholderQR<Mat5>(Mat5::Random()).householderQ();
      Vec5 ev = uniform_vec(rng, -8.0, 0.0);
      for (int i = 0; i < 5; ++i) ev[i] = std::pow(10.0, ev[i]);
      H = Q * ev.asDiagonal() * Q.transpose();
      H = 0.5 * (H + H.transpose()).eval();
    }
    const Vec5 b = uniform_vec(rng, -100.0, 100.0);
    const Vec5 ref = H.llt().solve(b);
    const Vec5 x = solve_spd(H, b);
    // Backward-stable solves agree to ~cond(H) * eps relative.
    const double cond = H.eigenvalues().real().maxCoeff() / H.eigenvalues().real().minCoeff();
    const double err = (x - ref).norm() / ref.norm() / (cond * 1e-16);
    worst = std::max(worst, err);
    ASSERT_LT(err, 100.0) << "trial " << trial;
    ASSERT_LT((H * x - b).norm(), 1e-9 * (H.norm() * x.norm() + b.norm())) << "trial " << trial;
  }
  report("max_error_over_cond_eps", worst);
  Mat5 indefinite = Mat5::Identity();
  indefinite(3, 3) = -1.0;
  EXPECT_TRUE(solve_spd(indefinite, Vec5::Ones()).array().isNaN().all());
  Mat5 with_nan = Mat5::Identity();
  with_nan(2, 1) = with_nan(1, 2) = std::nan("");
  EXPECT_TRUE(solve_spd(with_nan, Vec5::Ones()).array().isNaN().all());
}

// The closed loop evaluates the nominal model and the true plant in one call
// that shares the state's trigonometric products: it must give exactly what
// two separate evaluations give.
TEST(Model, TwoModelsAtOneStateEqualTwoEvaluations) {
  std::mt19937 rng(3u);
  const Model a(ModelParams::paper());
  ModelParams pb = ModelParams::paper();
  for (auto& l : pb.link) {
    l.mass_kg *= 1.7;
    l.length_m *= 0.9;
  }
  pb.gravity_mps2 = 9.7;
  const Model b(pb);
  for (int k = 0; k < 100; ++k) {
    const Trig t = Trig::of(uniform_vec(rng, -kPi, kPi));
    const Vec5 dth = uniform_vec(rng, -5.0, 5.0);
    Dynamics da, db, sa, sb;
    Model::dynamics_with(a.inertial(), 9.81, da, b.inertial(), 9.7, db, t, dth);
    Model::dynamics_with(a.inertial(), 9.81, t, dth, sa);
    b.dynamics(t, dth, sb);
    EXPECT_EQ(da.H, sa.H);
    EXPECT_EQ(da.B, sa.B);
    EXPECT_EQ(da.G, sa.G);
    EXPECT_EQ(db.H, sb.H);
    EXPECT_EQ(db.B, sb.B);
    EXPECT_EQ(db.G, sb.G);
  }
}

// The vectorised sin/cos behind Trig::of (src/numerics/fast_math.cpp) against
// libm: link-angle range, a wide range, lengths that exercise the vector
// tails, quadrant boundaries, and the libm fallback for huge / non-finite input.
TEST(Model, VectorisedSinCosMatchesLibm) {
  std::mt19937_64 g(99u);
  std::uniform_real_distribution<double> links(-7.0, 7.0), wide(-1e5, 1e5);
  double worst_ulp = 0.0;
  for (int len : {1, 3, 4, 5, 9, 64}) {
    for (int rep = 0; rep < 200; ++rep) {
      std::vector<double> x(static_cast<std::size_t>(len)), sn(x.size()), cs(x.size());
      for (std::size_t i = 0; i < x.size(); ++i) x[i] = (i + rep) % 3 ? links(g) : wide(g);
      if (rep == 0) x[0] = kPi / 2 * static_cast<double>(len % 5) - 1e-13;  // at a quadrant edge
      sincos_in_place(x.data(), sn.data(), cs.data(), len);
      for (std::size_t i = 0; i < x.size(); ++i) {
        const double rs = std::sin(x[i]), rc = std::cos(x[i]);
        // ulp of the larger of |sin|, |cos| (=> absolute accuracy near the zeros).
        const double ulp = std::ldexp(1.0, std::ilogb(std::max(std::abs(rs), std::abs(rc))) - 52);
        const double e = std::max(std::abs(sn[i] - rs), std::abs(cs[i] - rc)) / ulp;
        worst_ulp = std::max(worst_ulp, e);
        ASSERT_LE(e, 2.0) << "x = " << x[i];
      }
    }
  }
  report("max_error_ulp", worst_ulp);
  double x[5] = {0.0, -0.0, 1e6, std::nan(""), INFINITY}, sn[5], cs[5];
  sincos_in_place(x, sn, cs, 5);  // one huge value: the whole array through libm
  EXPECT_EQ(sn[0], 0.0);
  EXPECT_EQ(cs[0], 1.0);
  EXPECT_EQ(sn[2], std::sin(1e6));
  EXPECT_TRUE(std::isnan(sn[3]) && std::isnan(cs[3]));
  EXPECT_TRUE(std::isnan(sn[4]) && std::isnan(cs[4]));
  const Vec5 th = (Vec5() << 0.1, -0.2, 0.3, 2.0, -3.0).finished();
  const Trig t = Trig::of(th);
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(t.s[i], std::sin(th[i]), 2.3e-16);
    EXPECT_NEAR(t.c[i], std::cos(th[i]), 2.3e-16);
  }
}

TEST(Model, FirstMomentsAndDiagonalMatchSpec) {
  const Model& model = paper_model();
  const auto& L = model.params().link;
  double m[5], l[5], d[5], I[5];
  for (int i = 0; i < 5; ++i) {
    m[i] = L[i].mass_kg;
    l[i] = L[i].length_m;
    d[i] = L[i].com_m;
    I[i] = L[i].inertia_kgm2;
  }
  const double mu[5] = {m[0] * d[0] + l[0] * (m[1] + m[2] + m[3] + m[4]), m[1] * d[1] + l[1] * (m[2] + m[3] + m[4]),
                        m[2] * d[2], m[3] * (l[3] - d[3]) + l[3] * m[4], m[4] * (l[4] - d[4])};
  const double Hd[5] = {I[0] + m[0] * d[0] * d[0] + l[0] * l[0] * (m[1] + m[2] + m[3] + m[4]),
                        I[1] + m[1] * d[1] * d[1] + l[1] * l[1] * (m[2] + m[3] + m[4]), I[2] + m[2] * d[2] * d[2],
                        I[3] + m[3] * (l[3] - d[3]) * (l[3] - d[3]) + l[3] * l[3] * m[4],
                        I[4] + m[4] * (l[4] - d[4]) * (l[4] - d[4])};
  std::mt19937 rng(7u);
  const Mat5 H = model.mass_matrix(uniform_vec(rng, -kPi, kPi));
  double err = 0.0;
  for (int i = 0; i < 5; ++i) {
    err = std::max(err, std::abs(model.first_moment(i) - mu[i]) / mu[i]);
    err = std::max(err, std::abs(H(i, i) - Hd[i]) / Hd[i]);
  }
  EXPECT_NEAR(H(2, 3), 0.0, 0.0);
  EXPECT_NEAR(H(2, 4), 0.0, 0.0);
  report("max relative error of mu_i, H_ii", err);
  EXPECT_LT(err, 1e-14);
}

// ---------------------------------------------------------------------------
// Kinematics against the paper's eq. 1 (written out here, not from the model).
TEST(Model, KinematicsMatchPaperEquation1) {
  const Model& model = paper_model();
  const auto& L = model.params().link;
  std::mt19937 rng(11u);
  double err = 0.0;
  for (int n = 0; n < 1000; ++n) {
    const Vec5 th = uniform_vec(rng, -kPi, kPi);
    auto up = [&](int i, double len) { return Vec2(len * std::sin(th[i]), len * std::cos(th[i])); };
    auto down = [&](int i, double len) { return Vec2(len * std::sin(th[i]), -len * std::cos(th[i])); };
    const Vec2 knee = up(0, L[0].length_m);
    const Vec2 hip = knee + up(1, L[1].length_m);
    const Vec2 top = hip + up(2, L[2].length_m);
    const Vec2 sknee = hip + down(3, L[3].length_m);
    const Vec2 foot = sknee + down(4, L[4].length_m);
    // link COMs: d_i above the lower joint in upright posture (docs/MODEL.md §1)
    const Vec2 com[5] = {up(0, L[0].com_m), knee + up(1, L[1].com_m), hip + up(2, L[2].com_m),
                         hip + down(3, L[3].length_m - L[3].com_m), sknee + down(4, L[4].length_m - L[4].com_m)};
    Vec2 total = Vec2::Zero();
    for (int i = 0; i < 5; ++i) {
      total += L[i].mass_kg * com[i];
      err = std::max(err, (model.link_com_position(i, th) - com[i]).cwiseAbs().maxCoeff());
    }
    total /= model.total_mass();
    err = std::max(err, model.position(Point::StanceFoot, th).cwiseAbs().maxCoeff());
    err = std::max(err, (model.position(Point::StanceKnee, th) - knee).cwiseAbs().maxCoeff());
    err = std::max(err, (model.position(Point::Hip, th) - hip).cwiseAbs().maxCoeff());
    err = std::max(err, (model.position(Point::TorsoTop, th) - top).cwiseAbs().maxCoeff());
    err = std::max(err, (model.position(Point::SwingKnee, th) - sknee).cwiseAbs().maxCoeff());
    err = std::max(err, (model.position(Point::SwingFoot, th) - foot).cwiseAbs().maxCoeff());
    err = std::max(err, (model.position(Point::Com, th) - total).cwiseAbs().maxCoeff());
  }
  report("max |position - eq.1| (m)", err);
  EXPECT_LT(err, 3e-15);
}

// ---------------------------------------------------------------------------
// 2. H = sum_i m_i J_i^T J_i + diag(I_i), from the link COM Jacobians.
TEST(Model, MassMatrixEqualsJacobianSum) {
  const Model& model = paper_model();
  const auto& L = model.params().link;
  std::mt19937 rng(12345u);
  double err = 0.0;
  for (int n = 0; n < 2000; ++n) {
    const Vec5 theta = uniform_vec(rng, -kPi, kPi);
    Mat5 Hj = Mat5::Zero();
    for (int i = 0; i < 5; ++i) {
      const Mat25 J = model.link_com_jacobian(i, theta);
      Hj += L[i].mass_kg * J.transpose() * J;
      Hj(i, i) += L[i].inertia_kgm2;  // every link rotates at rate +-dtheta_i
    }
    const Mat5 H = model.mass_matrix(theta);
    err = std::max(err, max_abs(H - Hj) / max_abs(H));
  }
  report("max |H - sum m J^T J - I| / max|H|", err);
  EXPECT_LT(err, 4e-15);
}

TEST(Model, LinkComJacobianMatchesFiniteDifferences) {
  const Model& model = paper_model();
  std::mt19937 rng(99u);
  const double eps = 1e-6;
  double err = 0.0;
  for (int n = 0; n < 500; ++n) {
    const Vec5 theta = uniform_vec(rng, -kPi, kPi);
    for (int i = 0; i < 5; ++i) {
      const Mat25 J = model.link_com_jacobian(i, theta);
      Mat25 Jfd;
      for (int k = 0; k < 5; ++k) {
        Vec5 tp = theta, tm = theta;
        tp[k] += eps;
        tm[k] -= eps;
        Jfd.col(k) = (model.link_com_position(i, tp) - model.link_com_position(i, tm)) / (2.0 * eps);
      }
      err = std::max(err, max_abs(J - Jfd));
    }
    // Named points too (Jacobian against position).
    for (Point p : {Point::StanceKnee, Point::Hip, Point::TorsoTop, Point::SwingKnee, Point::SwingFoot, Point::Com}) {
      const Mat25 J = model.jacobian(p, theta);
      Mat25 Jfd;
      for (int k = 0; k < 5; ++k) {
        Vec5 tp = theta, tm = theta;
        tp[k] += eps;
        tm[k] -= eps;
        Jfd.col(k) = (model.position(p, tp) - model.position(p, tm)) / (2.0 * eps);
      }
      err = std::max(err, max_abs(J - Jfd));
    }
  }
  report("max |J - FD(position)| (m/rad)", err);
  EXPECT_LT(err, 2e-9);
}

TEST(Model, JacobianDotTimesVelocityMatchesFiniteDifferences) {
  const Model& model = paper_model();
  std::mt19937 rng(4242u);
  const double dt = 1e-6;
  double err = 0.0;
  for (int n = 0; n < 500; ++n) {
    const Vec5 theta = uniform_vec(rng, -kPi, kPi);
    const Vec5 dtheta = uniform_vec(rng, -3.0, 3.0);
    for (Point p : {Point::StanceFoot, Point::StanceKnee, Point::Hip, Point::TorsoTop, Point::SwingKnee,
                    Point::SwingFoot, Point::Com}) {
      const Mat25 Jp = model.jacobian(p, theta + dtheta * dt);
      const Mat25 Jm = model.jacobian(p, theta - dtheta * dt);
      const Vec2 fd = (Jp - Jm) / (2.0 * dt) * dtheta;
      const Vec2 an = model.jacobian_dot_times_velocity(p, theta, dtheta);
      err = std::max(err, (an - fd).cwiseAbs().maxCoeff());
    }
  }
  report("max |Jdot dtheta - FD| (m/s^2)", err);
  EXPECT_LT(err, 4e-9);
}

// ---------------------------------------------------------------------------
// 3. Christoffel structure: C from central differences of H.
TEST(Model, CoriolisStructureFromChristoffelSymbols) {
  const Model& model = paper_model();
  std::mt19937 rng(31415u);
  const double eps = 1e-6;
  double skew_err = 0.0, b_vs_c = 0.0, b_vs_lagrange = 0.0;
  for (int n = 0; n < 300; ++n) {
    const Vec5 theta = uniform_vec(rng, -kPi, kPi);
    const Vec5 dth = uniform_vec(rng, -3.0, 3.0);
    Mat5 dH[5];
    for (int k = 0; k < 5; ++k) dH[k] = dH_dtheta(model, theta, k, eps);
    // c_ijk = 1/2 (dH_ij/dth_k + dH_ik/dth_j - dH_jk/dth_i), C_ij = sum_k c_ijk dth_k
    Mat5 C = Mat5::Zero();
    for (int i = 0; i < 5; ++i)
      for (int j = 0; j < 5; ++j)
        for (int k = 0; k < 5; ++k) C(i, j) += 0.5 * (dH[k](i, j) + dH[j](i, k) - dH[i](j, k)) * dth[k];
    // Hdot along the motion, by its own central difference.
    const Mat5 Hdot = (model.mass_matrix(theta + dth * eps) - model.mass_matrix(theta - dth * eps)) / (2.0 * eps);
    const Mat5 N = Hdot - 2.0 * C;
    const double scale = std::max(1.0, max_abs(Hdot));
    skew_err = std::max(skew_err, max_abs(N + N.transpose()) / scale);

    const Vec5 B = model.bias(theta, dth);
    const double bscale = std::max(1.0, B.cwiseAbs().maxCoeff());
    b_vs_c = std::max(b_vs_c, (B - C * dth).cwiseAbs().maxCoeff() / bscale);

    // Lagrange: B = Hdot dth - 1/2 d/dtheta (dth^T H dth)
    Vec5 grad;
    for (int k = 0; k < 5; ++k) {
      Vec5 tp = theta, tm = theta;
      tp[k] += eps;
      tm[k] -= eps;
      grad[k] = (dth.dot(model.mass_matrix(tp) * dth) - dth.dot(model.mass_matrix(tm) * dth)) / (2.0 * eps);
    }
    const Vec5 BL = Hdot * dth - 0.5 * grad;
    b_vs_lagrange = std::max(b_vs_lagrange, (B - BL).cwiseAbs().maxCoeff() / bscale);
  }
  report("max |N + N^T| / max|Hdot|, N = Hdot - 2C", skew_err);
  report("max |B - C dtheta| / max|B|", b_vs_c);
  report("max |B - (Hdot dtheta - 1/2 grad dtheta^T H dtheta)| / max|B|", b_vs_lagrange);
  EXPECT_LT(skew_err, 3e-8);
  EXPECT_LT(b_vs_c, 1.5e-8);
  EXPECT_LT(b_vs_lagrange, 2e-8);
}

// B contains only squared velocities: B(theta, dth) is even in dth and
// B(theta, c dth) = c^2 B(theta, dth).
TEST(Model, BiasIsQuadraticInVelocity) {
  const Model& model = paper_model();
  std::mt19937 rng(2718u);
  double err = 0.0;
  for (int n = 0; n < 500; ++n) {
    const Vec5 theta = uniform_vec(rng, -kPi, kPi);
    const Vec5 dth = uniform_vec(rng, -3.0, 3.0);
    const Vec5 B = model.bias(theta, dth);
    const double scale = std::max(1.0, B.cwiseAbs().maxCoeff());
    err = std::max(err, (model.bias(theta, -dth) - B).cwiseAbs().maxCoeff() / scale);
    err = std::max(err, (model.bias(theta, 2.5 * dth) - 6.25 * B).cwiseAbs().maxCoeff() / scale);
    EXPECT_EQ(model.bias(theta, Vec5::Zero()).cwiseAbs().maxCoeff(), 0.0);
  }
  report("max quadratic-homogeneity error (relative)", err);
  EXPECT_LT(err, 1e-13);
}

// ---------------------------------------------------------------------------
// 4. G = dV/dtheta, and V = g sum m_i y_com,i.
TEST(Model, GravityIsGradientOfPotential) {
  const Model& model = paper_model();
  const auto& L = model.params().link;
  const double g = model.params().gravity_mps2;
  std::mt19937 rng(161803u);
  const double eps = 1e-6;
  double grad_err = 0.0, pot_err = 0.0;
  for (int n = 0; n < 2000; ++n) {
    const Vec5 theta = uniform_vec(rng, -kPi, kPi);
    const Vec5 G = model.gravity(theta);
    Vec5 fd;
    for (int k = 0; k < 5; ++k) {
      Vec5 tp = theta, tm = theta;
      tp[k] += eps;
      tm[k] -= eps;
      fd[k] = (model.potential_energy(tp) - model.potential_energy(tm)) / (2.0 * eps);
    }
    grad_err = std::max(grad_err, (G - fd).cwiseAbs().maxCoeff());
    double V = 0.0;
    for (int i = 0; i < 5; ++i) V += g * L[i].mass_kg * model.link_com_position(i, theta)[1];
    pot_err = std::max(pot_err, std::abs(V - model.potential_energy(theta)));
  }
  report("max |G - FD grad V| (N m)", grad_err);
  report("max |V - g sum m y_com| (J)", pot_err);
  EXPECT_LT(grad_err, 5e-7);
  EXPECT_LT(pot_err, 1e-12);
}

// Kinetic energy from the link velocities (independent of H).
TEST(Model, KineticEnergyFromLinkVelocities) {
  const Model& model = paper_model();
  const auto& L = model.params().link;
  std::mt19937 rng(5u);
  double err = 0.0;
  for (int n = 0; n < 1000; ++n) {
    const Vec5 theta = uniform_vec(rng, -kPi, kPi);
    const Vec5 dth = uniform_vec(rng, -3.0, 3.0);
    double K = 0.0;
    for (int i = 0; i < 5; ++i) {
      const Vec2 v = model.link_com_jacobian(i, theta) * dth;
      K += 0.5 * L[i].mass_kg * v.squaredNorm() + 0.5 * L[i].inertia_kgm2 * dth[i] * dth[i];
    }
    err = std::max(err, std::abs(K - model.kinetic_energy(theta, dth)) / std::max(1.0, K));
  }
  report("max |K - sum(1/2 m v^2 + 1/2 I w^2)| / K", err);
  EXPECT_LT(err, 2e-14);
}

// ---------------------------------------------------------------------------
// 5. Energy conservation (tau = 0, gravity on) with RK4 on the absolute model.
struct State {
  Vec5 th, dth;
};

State deriv(const Model& m, const State& s) { return {s.dth, m.forward_dynamics(s.th, s.dth, Vec5::Zero())}; }

State axpy(const State& s, double a, const State& k) { return {s.th + a * k.th, s.dth + a * k.dth}; }

double energy(const Model& m, const State& s) { return m.kinetic_energy(s.th, s.dth) + m.potential_energy(s.th); }

// Largest |E(t) - E(0)| over [0, t_end] with step h.
double rk4_energy_drift(const Model& m, State s, double h, double t_end) {
  const int n = static_cast<int>(std::lround(t_end / h));
  const double e0 = energy(m, s);
  double drift = 0.0;
  for (int k = 0; k < n; ++k) {
    const State k1 = deriv(m, s);
    const State k2 = deriv(m, axpy(s, 0.5 * h, k1));
    const State k3 = deriv(m, axpy(s, 0.5 * h, k2));
    const State k4 = deriv(m, axpy(s, h, k3));
    s.th += h / 6.0 * (k1.th + 2.0 * k2.th + 2.0 * k3.th + k4.th);
    s.dth += h / 6.0 * (k1.dth + 2.0 * k2.dth + 2.0 * k3.dth + k4.dth);
    drift = std::max(drift, std::abs(energy(m, s) - e0));
  }
  return drift;
}

// States: large swings (+-1 rad) about the hanging equilibrium (links 1-3 at
// pi, links 4-5 at 0) with +-0.5 rad/s, so the motion is strongly nonlinear
// but bounded for the whole second. (A chain falling from upright whips the
// light swing shank to ~75 rad/s within 1 s; RK4 at h = 4e-3 is then far from
// its asymptotic regime and no order can be read off.)
//
// Why the [3.5, 4.5] band is applied to the finest halving (and to the
// least-squares slope over all four h), while the coarser halvings are only
// bounded to [3.5, 5.5]: RK4's energy error is h^4 only through the
// nonlinear terms; on the linear part of the motion it is h^5 (for an
// oscillator |R(i w h)|^2 = 1 - (w h)^6 / 72), and the fastest linear mode
// here is 35 rad/s (w h = 0.14 at h = 4e-3). The observed order therefore
// starts near 5 at coarse h and settles to 4 as h shrinks. A non-conservative
// model (wrong B or G) gives a drift that does not vanish with h: order ~ 0.
void expect_energy_conserved_at_fourth_order(const Model& model) {
  std::mt19937 rng(8675309u);
  const double hs[4] = {4e-3, 2e-3, 1e-3, 5e-4};
  const double t_end = 1.0;
  double worst_drift_fine = 0.0, worst_rel_fine = 0.0, min_order = 1e9, max_order = -1e9;
  double min_fine = 1e9, max_fine = -1e9, min_slope = 1e9, max_slope = -1e9;
  for (int trial = 0; trial < 4; ++trial) {
    Vec5 th = uniform_vec(rng, -1.0, 1.0);
    th.head<3>().array() += kPi;
    const State s0{th, uniform_vec(rng, -0.5, 0.5)};
    double drift[4];
    for (int k = 0; k < 4; ++k) drift[k] = rk4_energy_drift(model, s0, hs[k], t_end);
    std::cout << "  state " << trial << ": E0 = " << energy(model, s0) << " J, max|E(t)-E0| for h = 4,2,1,0.5 ms:";
    for (double d : drift) std::cout << " " << d;
    std::cout << " J, orders:";
    for (int k = 0; k + 1 < 4; ++k) {
      const double order = std::log2(drift[k] / drift[k + 1]);
      std::cout << " " << order;
      min_order = std::min(min_order, order);
      max_order = std::max(max_order, order);
      EXPECT_GT(order, 3.5) << "state " << trial << " h = " << hs[k];
      EXPECT_LT(order, 5.5) << "state " << trial << " h = " << hs[k];
    }
    const double fine = std::log2(drift[2] / drift[3]);
    min_fine = std::min(min_fine, fine);
    max_fine = std::max(max_fine, fine);
    EXPECT_GT(fine, 3.5) << "state " << trial;
    EXPECT_LT(fine, 4.5) << "state " << trial;
    // least-squares slope of log(drift) against log(h)
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int k = 0; k < 4; ++k) {
      const double x = std::log(hs[k]), y = std::log(drift[k]);
      sx += x, sy += y, sxx += x * x, sxy += x * y;
    }
    const double slope = (4 * sxy - sx * sy) / (4 * sxx - sx * sx);
    std::cout << ", fitted order " << slope << "\n";
    min_slope = std::min(min_slope, slope);
    max_slope = std::max(max_slope, slope);
    EXPECT_GT(slope, 3.5) << "state " << trial;
    EXPECT_LT(slope, 4.5) << "state " << trial;
    worst_drift_fine = std::max(worst_drift_fine, drift[2]);
    worst_rel_fine = std::max(worst_rel_fine, drift[2] / (model.total_mass() * model.params().gravity_mps2));
  }
  report("max energy drift at h = 1e-3 over 1 s (J)", worst_drift_fine);
  report("max energy drift at h = 1e-3 / (M g * 1 m)", worst_rel_fine);
  report("min order over all halvings", min_order);
  report("max order over all halvings", max_order);
  report("min order 1e-3 -> 5e-4", min_fine);
  report("max order 1e-3 -> 5e-4", max_fine);
  report("min fitted order", min_slope);
  report("max fitted order", max_slope);
  EXPECT_LT(worst_drift_fine, 5e-4);
}

TEST(Model, EnergyConservedUnforcedWithFourthOrderDrift) { expect_energy_conserved_at_fourth_order(paper_model()); }

// The same with motor rotors (docs/MODEL.md §2, "Rotor inertia"): the book's RABBIT
// with FROST's J = 3.32e-4 kg m^2, N = 50. A B missing the rotors' part of H would
// not conserve the energy (it has none: J N^2 R is constant).
TEST(Model, EnergyConservedUnforcedWithRotors) {
  ModelParams p = ModelParams::rabbit_book();
  p.rotor = {3.32e-4, 50.0};
  expect_energy_conserved_at_fourth_order(Model(p));
}

}  // namespace
}  // namespace biped
