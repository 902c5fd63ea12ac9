// Rotor inertia (model.rotor, docs/MODEL.md §2 "Rotor inertia"): J N^2 on each of
// the four actuated relative joints, added once in the shared H. Checked against
// what the kernel does not compute itself: the kinetic energy of the links plus
// sum_j 1/2 J N^2 dq_j^2 with dq from the relative-angle map, H in relative
// angles, the impact map's momentum, double support; and J = 0 against the
// rigid-link model to the bit. Energy under RK4 is in tests/test_model.cpp, the
// lanes in tests/test_batch.cpp.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <bit>
#include <cstdint>
#include <random>

#include "biped/gait/clock_gait.hpp"
#include "biped/model/double_support.hpp"
#include "biped/model/impact.hpp"
#include "biped/model/relative.hpp"
#include "biped/plant/true_plant.hpp"
#include "support.hpp"

namespace biped {
namespace {

using namespace test_support;

// FROST's RABBIT motors (ayonga/frost-dev example/rabbit/urdf/five_link_walker.urdf).
ModelParams book_with_rotors(double J = 3.32e-4, double N = 50.0) {
  ModelParams p = ModelParams::rabbit_book();
  p.rotor = {J, N};
  return p;
}

bool same_bits(const Mat5& a, const Mat5& b) {
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      if (std::bit_cast<std::uint64_t>(a(i, j)) != std::bit_cast<std::uint64_t>(b(i, j))) return false;
  return true;
}

// sum_i (1/2 m_i |v_i|^2 + 1/2 I_i w_i^2) + sum_j 1/2 J N^2 dq_j^2, dq = T dtheta.
double kinetic_by_parts(const Model& m, const Vec5& theta, const Vec5& dth) {
  const auto& p = m.params();
  double K = 0.0;
  for (int i = 0; i < 5; ++i) {
    const Vec2 v = m.link_com_jacobian(i, theta) * dth;
    K += 0.5 * p.link[i].mass_kg * v.squaredNorm() + 0.5 * p.link[i].inertia_kgm2 * dth[i] * dth[i];
  }
  const Vec5 dq = to_relative(dth);
  for (int j = 1; j < 5; ++j) K += 0.5 * p.rotor.inertia_kgm2 * p.rotor.gear_ratio * p.rotor.gear_ratio * dq[j] * dq[j];
  return K;
}

TEST(Rotor, ZeroInertiaIsTheRigidLinkModelToTheBit) {
  std::mt19937 rng(3u);
  for (const ModelParams& base : {ModelParams::paper(), ModelParams::rabbit(), ModelParams::rabbit_book()}) {
    ModelParams geared = base;
    geared.rotor = {0.0, 50.0};  // a gear ratio without a rotor adds nothing
    ModelParams negative_zero = base;
    negative_zero.rotor = {-0.0, 7.0};
    const Model a(base), b(geared), c(negative_zero);
    for (int n = 0; n < 200; ++n) {
      const Vec5 th = uniform_vec(rng, -kPi, kPi), dth = uniform_vec(rng, -3.0, 3.0);
      const Dynamics da = a.dynamics(th, dth), db = b.dynamics(th, dth), dc = c.dynamics(th, dth);
      ASSERT_TRUE(same_bits(da.H, db.H) && same_bits(da.H, dc.H));
      ASSERT_EQ(da.B, db.B);
      ASSERT_EQ(da.G, db.G);
    }
  }
}

// The independent kinetic energy, and H itself: sum m J^T J + diag(I) + J N^2 T^T D T,
// D = diag(0, 1, 1, 1, 1) (the ankle q0 has no motor).
TEST(Rotor, MassMatrixIsTheLinksPlusTheReflectedInertiaOfEachJoint) {
  std::mt19937 rng(11u);
  Mat5 D = Mat5::Identity();
  D(0, 0) = 0.0;
  double ke_err = 0.0, h_err = 0.0;
  for (const ModelParams& p : {book_with_rotors(), book_with_rotors(0.01, 20.0), [] {
                                 ModelParams q = ModelParams::paper();
                                 q.rotor = {2e-4, 80.0};
                                 return q;
                               }()}) {
    const Model m(p);
    const double JN2 = p.rotor.inertia_kgm2 * p.rotor.gear_ratio * p.rotor.gear_ratio;
    for (int n = 0; n < 500; ++n) {
      const Vec5 th = uniform_vec(rng, -kPi, kPi), dth = uniform_vec(rng, -3.0, 3.0);
      const double K = kinetic_by_parts(m, th, dth);
      ke_err = std::max(ke_err, std::abs(m.kinetic_energy(th, dth) - K) / std::max(1.0, K));
      Mat5 H = JN2 * T_matrix().transpose() * D * T_matrix();
      for (int i = 0; i < 5; ++i) {
        const Mat25 J = m.link_com_jacobian(i, th);
        H += p.link[i].mass_kg * J.transpose() * J;
        H(i, i) += p.link[i].inertia_kgm2;
      }
      h_err = std::max(h_err, max_abs(m.mass_matrix(th) - H) / max_abs(H));
    }
  }
  report("max |K - (links + rotors)| / K", ke_err);
  report("max |H - (sum m J^T J + I + J N^2 T^T D T)| / max|H|", h_err);
  EXPECT_LT(ke_err, 2e-14);
  EXPECT_LT(h_err, 5e-15);
}

// In relative angles the rotors are J N^2 on the diagonal of rows q1..q4 and nothing else.
TEST(Rotor, InRelativeAnglesTheRotorsAreOnTheActuatedDiagonal) {
  const Model rigid(ModelParams::rabbit_book()), geared(book_with_rotors());
  const double JN2 = 3.32e-4 * 50.0 * 50.0;
  std::mt19937 rng(12u);
  double err = 0.0;
  for (int n = 0; n < 200; ++n) {
    const Vec5 q = uniform_vec(rng, -1.5, 1.5), dq = uniform_vec(rng, -3.0, 3.0);
    const RelativeDynamics a = relative_dynamics(rigid, q, dq), b = relative_dynamics(geared, q, dq);
    Mat5 want = a.H;
    for (int j = 1; j < 5; ++j) want(j, j) += JN2;
    err = std::max(err, max_abs(b.H - want) / max_abs(want));
    EXPECT_EQ(a.B, b.B);  // B and G do not change
    EXPECT_EQ(a.G, b.G);
  }
  report("max |H_q(rotors) - H_q(rigid) - J N^2 diag(0,1,1,1,1)| / max|H_q|", err);
  EXPECT_LT(err, 3e-15);
}

// Energy under RK4 with rotors: tests/test_model.cpp, Model.EnergyConservedUnforcedWithRotors.

// The impact (docs/MODEL.md §2, "Rotor inertia"): a rigid rotation of the whole
// robot leaves every joint angle unchanged, so the rotors' terms of H drop out of
// the momentum the landing impulse cannot change; it is the links' angular momentum
// about the impact point, with or without rotors. The rotors do change the outcome.
TEST(Rotor, ImpactConservesTheLinksAngularMomentumAboutTheImpactPoint) {
  const Model rigid(ModelParams::rabbit_book()), m(book_with_rotors());
  Vec5 rotation;  // d theta of a rigid rotation: up-measured links one way, down-measured the other
  for (int i = 0; i < 5; ++i) rotation[i] = -kLinkUp[i];
  const Vec5 th0 = ClockGait(GaitParams{}, m.params()).at(GaitParams{}.period_s).theta;
  EXPECT_LT(max_abs((m.mass_matrix(th0) - rigid.mass_matrix(th0)) * rotation), 1e-13);
  std::mt19937_64 gen(42);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  int n = 0;
  double worst = 0.0, change = 0.0;
  while (n < 40) {
    Vec5 dth;
    for (int i = 0; i < 5; ++i) dth[i] = u(gen);
    if ((m.jacobian(Point::SwingFoot, th0) * dth)[1] >= 0.0) continue;  // the foot moving down
    ++n;
    const ImpactResult r = impact_map(m, th0, dth, 0.7);
    const Vec2 p = m.position(Point::SwingFoot, th0);
    const double L0 = angular_momentum_about(m, th0, dth, Vec2::Zero(), p);
    const double L1 = angular_momentum_about(m, th0, r.dtheta_plus, r.base_velocity_plus, p);
    worst = std::max(worst, std::abs(L1 - L0) / (1.0 + std::abs(L0)));
    EXPECT_LE(r.ke_after_J, r.ke_before_J + 1e-12);
    EXPECT_NEAR(r.ke_before_J, m.kinetic_energy(th0, dth), 1e-12 * (1.0 + r.ke_before_J));
    EXPECT_LT((m.jacobian(Point::SwingFoot, th0) * r.dtheta_plus + r.base_velocity_plus).norm(), 1e-11);
    change = std::max(change, (r.dtheta_plus - impact_map(rigid, th0, dth, 0.7).dtheta_plus).norm());
  }
  report("max |L+ - L-| / (1 + |L-|) about the impact point, with rotors", worst);
  report("max |dtheta+ (rotors) - dtheta+ (rigid)| (rad/s)", change);
  EXPECT_LT(worst, 1e-14);
  EXPECT_GT(change, 1e-2);
}

// Double support with rotors: a passive motion keeps the energy and the front foot.
TEST(Rotor, DoubleSupportPassiveMotionConservesEnergy) {
  const Model m(book_with_rotors());
  Vec5 th, dth;
  th << 0.3, 0.18, 0.05, 0.4, 0.3;
  dth << 0.4, -0.3, 0.2, 0.5, -0.6;
  dth = double_support_velocity(m, th, dth);
  const Vec2 foot0 = m.position(Point::SwingFoot, th);
  auto energy = [&](const Vec5& a, const Vec5& b) { return m.kinetic_energy(a, b) + m.potential_energy(a); };
  const double e0 = energy(th, dth);
  auto f = [&](const Vec5& a, const Vec5& b) { return double_support_dynamics(m, a, b, Vec5::Zero()).ddtheta; };
  const double h = 1e-4;
  double drift = 0.0, foot = 0.0, kkt = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const Vec5 k1v = dth, k1a = f(th, dth);
    const Vec5 k2v = dth + 0.5 * h * k1a, k2a = f(th + 0.5 * h * k1v, k2v);
    const Vec5 k3v = dth + 0.5 * h * k2a, k3a = f(th + 0.5 * h * k2v, k3v);
    const Vec5 k4v = dth + h * k3a, k4a = f(th + h * k3v, k4v);
    th += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    dth += h / 6 * (k1a + 2 * k2a + 2 * k3a + k4a);
    drift = std::max(drift, std::abs(energy(th, dth) - e0));
    foot = std::max(foot, (m.position(Point::SwingFoot, th) - foot0).norm());
    kkt = std::max(kkt, (double_support_dynamics_projected(m, th, dth, Vec5::Zero()).ddtheta - f(th, dth)).norm());
  }
  report("energy_drift_J", drift);
  report("front_foot_drift_m", foot);
  report("max |KKT - projected| ddtheta", kkt);
  EXPECT_LT(drift, 1e-12);
  EXPECT_LT(foot, 5e-15);
  EXPECT_LT(kkt, 2e-13);
}

// The true plant keeps the nominal robot's rotors, also with a time-varying torso mass.
TEST(Rotor, TruePlantCarriesTheRotors) {
  const ModelParams p = book_with_rotors();
  const TruePlant plant(p, UncertaintyLaw::paper(0.6));
  Vec5 th;
  th << 0.1, -0.2, 0.05, 0.3, -0.1;
  for (double t : {0.0, 0.13, 0.41}) {
    Dynamics blended;
    Model::dynamics_with(plant.inertial_at(t), plant.gravity(), Trig::of(th), Vec5::Zero(), blended);
    const Mat5 built = plant.model_at(t).mass_matrix(th);
    EXPECT_EQ(plant.model_at(t).params().rotor, p.rotor);
    EXPECT_LT(max_abs(blended.H - built) / max_abs(built), 1e-14) << t;
  }
}

// What the rotors do to H at a typical posture (docs/MODEL.md §2's table): RABBIT
// of the book at mid-step of scenarios/rabbit_book.yaml's gait, FROST's motors.
TEST(Rotor, EffectOnHAtMidStep) {
  GaitParams g;
  g.step_length_m = 0.38;
  g.period_s = 0.67;
  g.hip_height_m = 0.75;
  g.clearance_m = 0.05;
  g.pendulum_length_m = 0.83;
  const Vec5 th = ClockGait(g, ModelParams::rabbit_book()).at(0.5 * g.period_s).theta;
  const Mat5 H0 = Model(ModelParams::rabbit_book()).mass_matrix(th), H1 = Model(book_with_rotors()).mass_matrix(th);
  auto cond = [](const Mat5& H) {
    const Eigen::SelfAdjointEigenSolver<Mat5> e(H);
    return e.eigenvalues().maxCoeff() / e.eigenvalues().minCoeff();
  };
  const Mat5 Hq0 = S_matrix().transpose() * H0 * S_matrix(), Hq1 = S_matrix().transpose() * H1 * S_matrix();
  std::cout << "  theta = " << th.transpose() << "\n  J N^2 = " << 3.32e-4 * 2500 << " kg m^2\n";
  for (int i = 0; i < 5; ++i) {
    std::cout << "  H(" << i + 1 << "," << i + 1 << "): " << H0(i, i) << " -> " << H1(i, i) << " ("
              << 100 * (H1(i, i) / H0(i, i) - 1) << " %);  H_q(" << i << "," << i << "): " << Hq0(i, i) << " -> "
              << Hq1(i, i) << " (" << 100 * (Hq1(i, i) / Hq0(i, i) - 1) << " %)\n";
    EXPECT_GT(H1(i, i), H0(i, i));
  }
  std::cout << "  cond(H): " << cond(H0) << " -> " << cond(H1) << ";  cond(H_q): " << cond(Hq0) << " -> " << cond(Hq1)
            << "\n";
  report("cond(H) rigid", cond(H0));
  report("cond(H) with rotors", cond(H1));
  report("cond(H_q) rigid", cond(Hq0));
  report("cond(H_q) with rotors", cond(Hq1));
  EXPECT_NEAR(H1(0, 0) - H0(0, 0), 0.83, 1e-12);  // theta_1 carries one joint's J N^2
  EXPECT_NEAR(H1(1, 1) - H0(1, 1), 1.66, 1e-12);  // theta_2..4 two
}

}  // namespace
}  // namespace biped
