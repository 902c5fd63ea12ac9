// Closed-loop properties of the controllers (issue: the paper's experiment).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <algorithm>
#include <iostream>
#include <vector>
#include <random>

#include "biped/control/ctc.hpp"
#include "biped/control/hybrid_smc.hpp"
#include "biped/control/wavelet_network.hpp"
#include "biped/sim/scenario.hpp"

using namespace biped;

namespace {

Scenario nominal_scenario() {
  Scenario sc = Scenario::paper();
  sc.uncertainty = UncertaintyLaw::none();
  return sc;
}

// e(t) of e'' + kd e' + kp e = 0 from (e0, v0).
double ctc_closed_form(double kp, double kd, double e0, double v0, double t) {
  const double disc = std::sqrt(kd * kd - 4.0 * kp);
  const double r1 = (-kd + disc) / 2.0, r2 = (-kd - disc) / 2.0;
  const double A = (v0 - r2 * e0) / (r1 - r2);
  const double B = e0 - A;
  return A * std::exp(r1 * t) + B * std::exp(r2 * t);
}

double ctc_residual(double h) {
  Scenario sc = nominal_scenario();
  sc.controllers = {Scenario::paper().controllers[0]};
  sc.sim.dt_s = h;
  sc.sim.duration_s = 0.3;
  const double e0[4] = {0.01, -0.02, 0.015, -0.005};
  const double v0[4] = {0.1, 0.0, -0.2, 0.05};
  for (int l = 0; l < 4; ++l) {
    sc.initial_q_offset[l + 1] = e0[l];
    sc.initial_dq_offset[l + 1] = v0[l];
  }
  const auto res = run_scenario(sc);
  double worst = 0.0;
  for (const auto& s : res.runs[0].result.trajectory.samples)
    for (int l = 0; l < 4; ++l) {
      const double exact = ctc_closed_form(1000.0, 500.0, e0[l], v0[l], s.t);
      worst = std::max(worst, std::abs((s.q[l + 1] - s.qd[l + 1]) - exact));
    }
  return worst;
}

}  // namespace

TEST(Ctc, NominalPlantFollowsLinearErrorDynamicsAtFourthOrder) {
  const double r1 = ctc_residual(2e-3), r2 = ctc_residual(1e-3), r3 = ctc_residual(5e-4);
  std::cout << "CTC closed-form residual: h=2ms " << r1 << ", 1ms " << r2 << ", 0.5ms " << r3 << "\n";
  EXPECT_LT(r2, 1e-7);
  const double order = std::log2(r2 / r3);
  EXPECT_GT(order, 3.5);
  EXPECT_LT(order, 4.8);
  EXPECT_GT(std::log2(r1 / r2), 3.5);
}

TEST(Controllers, UnactuatedRowCarriesExactlyZeroTorque) {
  for (SimMode mode : {SimMode::Continuous, SimMode::Sampled}) {
    Scenario sc = Scenario::paper();
    sc.sim.mode = mode;
    const auto res = run_scenario(sc);
    ASSERT_EQ(res.runs.size(), 3u);
    for (const auto& run : res.runs) {
      ASSERT_TRUE(run.result.ok()) << run.spec.name << ": " << run.result.reason;
      for (const auto& s : run.result.trajectory.samples) ASSERT_EQ(s.tau_q[0], 0.0) << run.spec.name << " t=" << s.t;
    }
  }
}

TEST(Controllers, CloseUnactuatedRowSolvesRowZero) {
  const Model model(ModelParams::paper());
  const Vec5 q = (Vec5() << 0.05, 0.4, -0.45, 0.0, 0.4).finished();
  const Vec5 dq = (Vec5() << 1.0, -0.5, 0.3, 2.0, -1.0).finished();
  const RelativeDynamics n = relative_dynamics(model, q, dq);
  Vec5 U, tau;
  close_unactuated_row(n, Vec4(1.0, -2.0, 3.0, -4.0), U, tau);
  EXPECT_EQ(tau[0], 0.0);
  // The acceleration the nominal model produces under tau is exactly U.
  const Vec5 acc = n.H.llt().solve(tau - n.B - n.G);
  EXPECT_LT((acc - U).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(Smc, SlidingVariableStaysInBoundaryLayerAfterReaching) {
  Scenario sc = nominal_scenario();
  sc.controllers = {Scenario::paper().controllers[1]};
  sc.initial_q_offset << 0.0, 0.01, -0.01, 0.008, -0.006;
  const auto res = run_scenario(sc);
  const auto& samples = res.runs[0].result.trajectory.samples;
  const auto& smc = sc.controllers[0].params_as<SmcParams>();
  const double phi = smc.phi, k = smc.k[0];
  double s0 = 0.0;
  for (int l = 0; l < 4; ++l) s0 = std::max(s0, std::abs(samples.front().s[l]));
  ASSERT_GT(s0, phi);                    // starts outside the layer
  const double t_reach = s0 / k + 0.01;  // |s| falls at least at rate k outside the layer
  double worst = 0.0;
  for (const auto& s : samples)
    if (s.t > t_reach)
      for (int l = 0; l < 4; ++l) worst = std::max(worst, std::abs(s.s[l]));
  std::cout << "SMC: s0 = " << s0 << ", max |s| after reaching = " << worst << " (Phi = " << phi << ")\n";
  EXPECT_LE(worst, phi);
}

TEST(HybridSmc, LearnsARepresentableUncertaintyAndLyapunovNeverIncreases) {
  // Synthetic plant: q_dd = U + Upsilon*, Upsilon*_l = C*_l . Gamma_l(x) exactly
  // representable by the controller's own networks (inputs: phase only, a
  // persistently exciting phase signal). Compensator off, so (17) with
  // E = E_hat = 0 gives dV/dt = -k s sat(s/Phi) <= 0.
  SmcParams p;
  p.compensator = false;
  p.k = Vec4::Constant(20.0);
  p.lambda_c = Vec4::Constant(1e5);
  p.wnn.inputs = {WnnInput::Phase};
  p.wnn.input_scale = {1.0};
  p.wnn.nodes = 3;
  p.wnn.grid_inputs = {0};  // evenly spaced translations: a well-conditioned basis
  p.wnn.centre_min = -0.8;
  p.wnn.centre_max = 0.8;
  p.wnn.dilation_min = 0.5;
  p.wnn.dilation_max = 0.5;
  const SlidingModeController ctrl(p, "hybrid_smc");
  const Model model(ModelParams::paper());
  const int n = ctrl.nodes();
  std::vector<double> cstar(4 * n);
  for (int i = 0; i < 4 * n; ++i) cstar[i] = 20.0 * std::sin(1.7 * i + 0.3);

  GaitSample ref{};
  ref.q = (Vec5() << 0.0, 0.4, -0.45, 0.0, 0.4).finished();
  ref.dq.setZero();
  ref.ddq.setZero();
  auto phase_at = [](double t) { return 0.5 + 0.5 * std::sin(7.0 * t) * std::cos(2.3 * t); };

  struct State {
    Vec5 q, dq;
    std::vector<double> x;
  };
  const int nx = ctrl.state_size();
  State st{ref.q, Vec5::Zero(), std::vector<double>(nx, 0.0)};
  st.q[1] += 0.002;  // start off the surface

  auto rhs = [&](double t, const State& s, Vec5& ddq, std::vector<double>& dx, Vec4& sv) {
    GaitSample r = ref;
    r.phase = phase_at(t);
    const RelativeDynamics nd = relative_dynamics(model, s.q, s.dq);
    ControlOutput out;
    ctrl.compute({t, &s.q, &s.dq, &r, &nd}, s.x, out, dx);
    ddq = out.U;
    double xin[1], gamma[WnnParams::kMaxNodes];
    for (int l = 0; l < 4; ++l) {
      ctrl.network(l).inputs_from({0, 0, 0, 0, 0, 0, 0, r.phase, 0, 0}, xin);
      ddq[l + 1] += ctrl.network(l).evaluate(xin, cstar.data() + l * n, gamma);
    }
    sv = out.s;
  };
  auto lyapunov = [&](const State& s, const Vec4& sv) {
    double v = 0.5 * sv.squaredNorm();
    for (int l = 0; l < 4; ++l)
      for (int j = 0; j < n; ++j) {
        const double ct = cstar[l * n + j] - s.x[ctrl.weights_offset(l) + j];
        v += ct * ct / (2.0 * p.lambda_c[l]);
      }
    return v;
  };
  auto weight_error = [&](const State& s) {
    double e2 = 0.0;
    for (int l = 0; l < 4; ++l)
      for (int j = 0; j < n; ++j) e2 += std::pow(cstar[l * n + j] - s.x[ctrl.weights_offset(l) + j], 2);
    return std::sqrt(e2);
  };

  const double h = 5e-4;
  Vec5 a;
  std::vector<double> dx(nx);
  Vec4 sv;
  rhs(0.0, st, a, dx, sv);
  double v_prev = lyapunov(st, sv);
  const double w_err0 = weight_error(st);
  double worst_increase = 0.0;
  for (int step = 0; step < 60000; ++step) {
    const double t = step * h;
    // RK4 on (q, dq, x)
    auto add = [&](const State& s, const Vec5& dq, const Vec5& ddq, const std::vector<double>& d, double c) {
      State o{s.q + c * dq, s.dq + c * ddq, s.x};
      for (int i = 0; i < nx; ++i) o.x[i] += c * d[i];
      return o;
    };
    Vec5 a1, a2, a3, a4;
    std::vector<double> d1(nx), d2(nx), d3(nx), d4(nx);
    rhs(t, st, a1, d1, sv);
    const State s2 = add(st, st.dq, a1, d1, 0.5 * h);
    rhs(t + 0.5 * h, s2, a2, d2, sv);
    const State s3 = add(st, s2.dq, a2, d2, 0.5 * h);
    rhs(t + 0.5 * h, s3, a3, d3, sv);
    const State s4 = add(st, s3.dq, a3, d3, h);
    rhs(t + h, s4, a4, d4, sv);
    st.q += (h / 6.0) * (st.dq + 2.0 * s2.dq + 2.0 * s3.dq + s4.dq);
    st.dq += (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
    for (int i = 0; i < nx; ++i) st.x[i] += (h / 6.0) * (d1[i] + 2.0 * d2[i] + 2.0 * d3[i] + d4[i]);
    rhs(t + h, st, a, dx, sv);
    const double v = lyapunov(st, sv);
    worst_increase = std::max(worst_increase, (v - v_prev) / std::max(v_prev, 1e-300));
    v_prev = v;
  }
  const double w_err = weight_error(st);
  std::cout << "WNN weight error " << w_err0 << " -> " << w_err << ", worst relative V increase per step "
            << worst_increase << "\n";
  EXPECT_LT(w_err, 0.05 * w_err0);
  EXPECT_LT(worst_increase, 1e-6);  // RK4 rounding only
}

// The WNN's vectorised exp (src/numerics/fast_math.cpp) against std::exp: the
// whole double range, the WNN's own range (exponents in [-60, 0]), array
// lengths that exercise the vector tails, and the special values.
TEST(Wnn, VectorisedExpMatchesStdExp) {
  std::mt19937_64 g(7u);
  std::uniform_real_distribution<double> wide(-745.0, 710.0), wnn(-60.0, 0.0);
  double worst = 0.0;
  for (int len : {1, 2, 3, 5, 7, 16, 33, 1000}) {
    for (int rep = 0; rep < 50; ++rep) {
      std::vector<double> x(static_cast<std::size_t>(len)), y;
      for (std::size_t i = 0; i < x.size(); ++i) x[i] = (i + rep) % 2 ? wide(g) : wnn(g);
      y = x;
      exp_in_place(y.data(), len);
      for (std::size_t i = 0; i < x.size(); ++i) {
        const double ref = std::exp(x[i]);
        if (std::isinf(ref)) {
          EXPECT_TRUE(std::isinf(y[i])) << "x = " << x[i];  // overflow above 709.78
        } else if (ref < 3.4e-308) {
          EXPECT_LE(y[i], 4e-308) << "x = " << x[i];  // 0 below -708, the value just above
        } else {
          const double rel = std::abs(y[i] - ref) / ref;
          worst = std::max(worst, rel);
          ASSERT_LE(rel, 4.0 * 2.22e-16) << "x = " << x[i];
        }
      }
    }
  }
  std::cout << "[ residual ] vectorised exp: max relative error " << worst << "\n";
  double special[] = {0.0, -0.0, 1.0, -1000.0, 1000.0, -INFINITY, INFINITY, NAN, 709.7, -708.0};
  exp_in_place(special, 10);
  EXPECT_EQ(special[0], 1.0);
  EXPECT_EQ(special[1], 1.0);
  EXPECT_NEAR(special[2], std::exp(1.0), 4e-16 * std::exp(1.0));
  EXPECT_EQ(special[3], 0.0);
  EXPECT_TRUE(std::isinf(special[4]));
  EXPECT_EQ(special[5], 0.0);
  EXPECT_TRUE(std::isinf(special[6]));
  EXPECT_TRUE(std::isnan(special[7]));
  EXPECT_NEAR(special[8], std::exp(709.7), 1e-15 * std::exp(709.7));
  EXPECT_NEAR(special[9], std::exp(-708.0), 1e-15 * std::exp(-708.0));
}

TEST(Determinism, SameSeedBitIdenticalDifferentSeedDifferentCentres) {
  const auto a = run_scenario(Scenario::paper());
  const auto b = run_scenario(Scenario::paper());
  for (std::size_t c = 0; c < a.runs.size(); ++c) {
    const auto& sa = a.runs[c].result.trajectory.samples;
    const auto& sb = b.runs[c].result.trajectory.samples;
    ASSERT_EQ(sa.size(), sb.size());
    for (std::size_t k = 0; k < sa.size(); ++k) {
      ASSERT_EQ(std::memcmp(sa[k].q.data(), sb[k].q.data(), sizeof(double) * 5), 0);
      ASSERT_EQ(std::memcmp(sa[k].tau_q.data(), sb[k].tau_q.data(), sizeof(double) * 5), 0);
      ASSERT_EQ(std::memcmp(sa[k].upsilon_hat.data(), sb[k].upsilon_hat.data(), sizeof(double) * 4), 0);
    }
  }
  WnnParams p1, p2;
  p2.seed = 2;
  const WaveletNetwork n1(p1, 0), n1b(p1, 0), n2(p2, 0), n1j(p1, 1);
  EXPECT_EQ(n1.centre(0, 0), n1b.centre(0, 0));
  EXPECT_NE(n1.centre(0, 0), n2.centre(0, 0));
  EXPECT_NE(n1.centre(0, 0), n1j.centre(0, 0));  // each joint's network differs
  for (int j = 0; j < n1.nodes(); ++j)
    for (int i = 0; i < n1.inputs(); ++i) {
      EXPECT_GE(n1.centre(j, i), p1.centre_min);
      EXPECT_LE(n1.centre(j, i), p1.centre_max);
      EXPECT_GE(n1.dilation(j, i), p1.dilation_min * (1 - 1e-12));
      EXPECT_LE(n1.dilation(j, i), p1.dilation_max * (1 + 1e-12));
    }
}

TEST(PaperExperiment, SlidingModeBeatsCtcByTwoOrdersOnEveryJoint) {
  const auto res = run_scenario(Scenario::paper());
  const auto& ctc = res.runs[0].metrics;
  for (int c = 1; c < 3; ++c) {
    const auto& m = res.runs[c].metrics;
    for (int l = 0; l < 4; ++l) {
      EXPECT_LT(100.0 * m.max_abs_error[l], ctc.max_abs_error[l])
          << res.runs[c].spec.name << " joint " << l + 1 << ": " << m.max_abs_error[l] << " vs CTC "
          << ctc.max_abs_error[l];
    }
  }
  // CTC's errors are of the paper's order (Table 2: 0.0835 0.0631 0.0233 0.0292).
  for (int l = 0; l < 4; ++l) {
    EXPECT_GT(ctc.max_abs_error[l], 5e-3);
    EXPECT_LT(ctc.max_abs_error[l], 0.2);
  }
}

TEST(Controllers, InvalidParametersNameTheField) {
  SmcParams p;
  p.phi = -0.1;
  try {
    SlidingModeController c(p, "hybrid_smc");
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("hybrid_smc.phi: must be > 0, got -0.1"), std::string::npos) << e.what();
  }
  CtcParams c;
  c.kp[2] = std::nan("");
  EXPECT_THROW(ComputedTorqueController{c}, std::invalid_argument);
  WnnParams w;
  w.nodes = 0;
  EXPECT_FALSE(w.problems().empty());
}
