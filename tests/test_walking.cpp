// Walking: the phase reference, the output-tracking controller, touchdown
// location, impacts inside a run, falls, the return map and the scenario loader.
#include <algorithm>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fmt/format.h>

#include <cstring>

#include "biped/sim/reference_table.hpp"
#include "biped/walk/poincare.hpp"
#include "biped/scenario/walk_output.hpp"
#include "biped/scenario/walk_scenario.hpp"

namespace biped {
namespace {

TEST(PhaseGait, DerivativesMatchFiniteDifferences) {
  const PhaseGait g(PhaseGaitParams{}, ModelParams::paper());
  const double h = 1e-5;
  for (double tau : {0.05, 0.3, 0.5, 0.77, 0.95}) {
    const PhaseSample s = g.at(tau), p = g.at(tau + h), m = g.at(tau - h);
    EXPECT_LT((s.dq_dtau - (p.q - m.q) / (2 * h)).norm(), 1e-7);
    EXPECT_LT((s.ddq_dtau2 - (p.dq_dtau - m.dq_dtau) / (2 * h)).norm(), 1e-5);
  }
}

TEST(PhaseGait, PhaseOfReferenceIsTauAndLegsExchange) {
  const Model m(ModelParams::paper());
  const PhaseGait g(PhaseGaitParams{}, ModelParams::paper());
  for (double tau : {0.0, 0.4, 1.0}) {
    const PhaseSample s = g.at(tau);
    const PhaseState ps = phase_of(m, 0.30, s.q, s.dq_dtau);
    EXPECT_NEAR(ps.tau, tau, 1e-12);
    EXPECT_NEAR(ps.dtau, 1.0, 1e-12);  // d tau / d tau along the reference
  }
  // The landing posture, relabelled, is the starting posture.
  EXPECT_LT((relabel_relative(g.at(1.0).q) - g.at(0.0).q).norm(), 1e-12);
  EXPECT_NEAR(m.position(Point::SwingFoot, g.at(1.0).theta)[1], 0.0, 1e-12);
  EXPECT_NEAR(m.position(Point::SwingFoot, g.at(1.0).theta)[0], 0.30, 1e-12);
}

// y_ddot computed by finite differences of y_dot along the commanded motion
// must equal the PD law's v: with a phase-indexed reference, the CTC of single
// support (control/ctc.hpp, closed by close_phase_indexed) linearises the output
// exactly on the nominal model.
TEST(PhaseIndexedControl, NominalModelGivesExactOutputDynamics) {
  const Model m(ModelParams::paper());
  const PhaseGait g(PhaseGaitParams{}, ModelParams::paper());
  CtcParams p;
  p.kp = Vec4(100, 200, 300, 400);
  p.kd = Vec4(10, 20, 30, 40);
  const ComputedTorqueController c(p);
  const PhaseSample r0 = g.at(0.4);
  const Vec5 q = r0.q + Vec5(0.01, -0.02, 0.015, 0.01, -0.01);
  const Vec5 dq = r0.dq_dtau * 2.0 + Vec5(0.1, 0.2, -0.1, 0.05, 0.3);
  auto ydot = [&](const Vec5& qq, const Vec5& dd) {
    const OutputReference r = phase_reference(m, g, qq, dd);
    return Vec4(dd.tail<4>() - r.hd1 * r.dtau);
  };
  const RelativeDynamics n = relative_dynamics(m, q, dq);
  const GaitSample ref = phase_indexed_sample(phase_reference(m, g, q, dq));
  ASSERT_TRUE(ref.phase_indexed);
  ControlOutput out;
  const ControlContext ctx{0.0, &q, &dq, &ref, &n};
  c.compute(ctx, {}, out, {});
  EXPECT_EQ(out.tau_q[0], 0.0);
  const Vec5 ddq = relative_forward_dynamics(m, q, dq, out.tau_q);
  EXPECT_LT((ddq - out.U).norm(), 1e-8);
  const double e = 1e-6;
  const Vec4 yddot = (ydot(q + e * dq, dq + e * ddq) - ydot(q - e * dq, dq - e * ddq)) / (2 * e);
  const Vec4 y = q.tail<4>() - ref.q.tail<4>(), dy = dq.tail<4>() - ref.dq.tail<4>();
  const Vec4 v = -p.kd.cwiseProduct(dy) - p.kp.cwiseProduct(y);
  EXPECT_LT((yddot - v).norm(), 1e-5 * (1.0 + v.norm()));
  EXPECT_GT(v.norm(), 1.0);  // not a trivial case
}

// Walking and single support run the same controllers: on a clock reference
// (no blend) walking hands the controller exactly the single-support reference,
// and so the same torques, bit for bit (there used to be a second copy of CTC,
// SMC and the WNN law for walking, whose clock case differed in the last bits).
TEST(PhaseIndexedControl, WalkingOnAClockReferenceGivesTheSingleSupportTorquesBitForBit) {
  const Scenario sc = Scenario::paper();
  const Model m(sc.model);
  const ClockGait gait(sc.gait, sc.model);
  const ReferenceTable table(gait, sc.sim.dt_s, 600, true);
  for (const auto& spec : sc.controllers) {
    const auto ctrl = spec.build();
    std::vector<double> x(ctrl->state_size(), 0.0), dx1(x.size()), dx2(x.size());
    for (std::size_t i = 0; i < x.size(); ++i)
      x[i] = 1e-3 * std::sin(1.0 + static_cast<double>(i));  // non-trivial adaptive state
    for (std::size_t n = 0; n <= 600; n += 37) {
      const double t = static_cast<double>(n) * sc.sim.dt_s;
      const GaitSample walk_ref = clock_walk_reference(gait, t);
      const GaitSample& single_ref = table.start(n);
      EXPECT_FALSE(walk_ref.phase_indexed);
      const Vec5 q = single_ref.q + Vec5(0.01, -0.02, 0.015, 0.01, -0.01),
                 dq = single_ref.dq + Vec5(0.1, 0.2, -0.1, 0.05, 0.3);
      const RelativeDynamics nom = relative_dynamics(m, q, dq);
      ControlOutput a, b;
      ctrl->compute({t, &q, &dq, &walk_ref, &nom}, x, a, dx1);
      ctrl->compute({t, &q, &dq, &single_ref, &nom}, x, b, dx2);
      EXPECT_EQ(std::memcmp(a.tau_q.data(), b.tau_q.data(), sizeof(double) * 5), 0) << spec.name << " t = " << t;
      EXPECT_TRUE(std::equal(dx1.begin(), dx1.end(), dx2.begin(),
                             [](double u, double v) { return std::memcmp(&u, &v, sizeof u) == 0; }))
          << spec.name << " t = " << t;
    }
  }
}

WalkScenario nominal(const std::string& kind, int steps) {
  WalkScenario sc;
  EXPECT_TRUE(set_walk_controller_kind(sc, kind));
  sc.walk.max_steps = steps;
  return sc;
}

TEST(Walking, NominalHybridSmcWalksWithValidImpactsAndLocatedTouchdowns) {
  const WalkRun run = run_walk(nominal("hybrid_smc", 8));
  const WalkResult& r = run.result;
  ASSERT_EQ(r.status, WalkStatus::Completed) << r.reason;
  ASSERT_EQ(r.steps.size(), 8u);
  for (const auto& s : r.steps) {
    EXPECT_TRUE(s.impact_valid) << s.impact_problem;
    EXPECT_LT(s.momentum_error, 1e-9);
    EXPECT_GT(s.ke_before_J - s.ke_after_J, 0.0);
    EXPECT_GT(s.impulse[1], 0.0);
    EXPECT_NEAR(s.length_m, 0.30, 2e-3);
    EXPECT_GT(s.duration_s, 0.3);
    EXPECT_LT(s.duration_s, 0.8);
    EXPECT_LT(s.max_abs_y_late, 1e-3);
    EXPECT_FALSE(s.scuffed);
  }
  // The touchdown sample of each step has the swing foot on the ground to far
  // better than the 1 ms step would give (1e-9 s at ~0.2 m/s is 2e-10 m).
  int checked = 0;
  for (std::size_t i = 0; i + 1 < r.rows.size(); ++i)
    if (r.rows[i + 1].step != r.rows[i].step) {
      EXPECT_LT(std::abs(r.rows[i].swing_foot[1]), 1e-10) << "step " << r.rows[i].step;
      EXPECT_GT(r.rows[i].hip[0] - r.rows[i].stance_foot[0], 0.0);
      ++checked;
    }
  // All 8 touchdowns: after the 8th impact the run records the first sample of
  // step 8 before it stops, so the last touchdown is followed by a step change too
  // (the test used to expect 7, which missed that row; not a code bug).
  EXPECT_EQ(checked, 8);
}

TEST(Walking, TooSlowAStartFallsBackAndIsReported) {
  WalkScenario sc = nominal("hybrid_smc", 5);
  sc.initial_phase_rate_per_s = 0.5;
  const WalkRun run = run_walk(sc);
  EXPECT_NE(run.result.status, WalkStatus::Completed);
  EXPECT_FALSE(run.result.reason.empty());
  EXPECT_TRUE(run.result.steps.empty());
}

TEST(Walking, UncertainPlantHybridSmcWalks) {
  WalkScenario sc = nominal("hybrid_smc", 6);
  sc.uncertainty = UncertaintyLaw::paper();
  const WalkRun run = run_walk(sc);
  ASSERT_EQ(run.result.status, WalkStatus::Completed) << run.result.reason;
  for (const auto& s : run.result.steps) {
    EXPECT_TRUE(s.impact_valid);
    EXPECT_LT(s.momentum_error, 1e-9);
    EXPECT_NEAR(s.length_m, 0.33, 5e-3);  // the true legs are 10 % longer
  }
}

// Nominal hybrid SMC has |lambda|max ~ 1.007 near its walked cycle (slow drift,
// docs/WALKING.md); the output-tracking CTC has a stable fixed point (0.937).
TEST(Walking, ReturnMapFixedPointIsStableForNominalCtc) {
  const WalkScenario sc = nominal("ctc", 1);
  const WalkRig rig(sc);
  WalkSetup setup = rig.setup();
  const PhaseSample s0 = rig.phase->at(0.0);
  ReturnMap map{&setup, sc.walk};
  // Start near the cycle: the reference start with the measured post-impact rate scale.
  WalkOptions o = sc.walk;
  o.max_steps = 20;
  o.record = false;
  const WalkResult warm = simulate_walk(setup, s0.q, s0.dq_dtau * 2.5, o);
  ASSERT_EQ(warm.steps.size(), 20u);
  const FixedPointResult fp =
      find_fixed_point(map, ReturnMap::project(warm.steps.back().q_plus, warm.steps.back().dq_plus));
  ASSERT_TRUE(fp.converged) << fp.message;
  EXPECT_LT(fp.residual, 1e-9);
  EXPECT_LT(fp.spectral_radius, 1.0);
  // P(z*) = z*: one more step returns to the same state.
  const auto z1 = map(fp.z);
  ASSERT_TRUE(z1.has_value());
  EXPECT_LT((*z1 - fp.z).norm(), 1e-8);
}

// The shipped nominal scenario (hybrid SMC, hip 0.58 m, clearance 0.08 m) walks
// 50 steps onto a limit cycle whose return map is stable. With the default gait
// (hip 0.60 m, clearance 0.04 m) |lambda|max = 1.007 (docs/WALKING.md).
TEST(Walking, ShippedNominalHybridSmcWalks50StepsOntoAStableLimitCycle) {
  const WalkScenario sc = load_walk_scenario(std::string(BIPED_SOURCE_DIR) + "/scenarios/walk.yaml");
  ASSERT_EQ(sc.controllers.at(0).kind, "hybrid_smc");
  ASSERT_EQ(sc.uncertainty_preset, "none");
  const WalkRig rig(sc);
  WalkSetup setup = rig.setup();
  setup.reference = sc.reference;
  Vec5 q, dq;
  initial_state_for_walk(setup, sc.initial_phase_rate_per_s, q, dq);
  WalkOptions o = sc.walk;
  o.record = false;
  const WalkResult walk = simulate_walk(setup, q, dq, o);
  ASSERT_EQ(walk.status, WalkStatus::Completed) << walk.reason;
  ASSERT_EQ(walk.steps.size(), 50u);
  for (const auto& s : walk.steps) EXPECT_TRUE(s.impact_valid) << s.impact_problem;
  // Converging: the last steps repeat (speed settled to 1e-4 m/s).
  EXPECT_NEAR(walk.steps[48].speed_mps, walk.steps[49].speed_mps, 1e-4);
  const ReturnMap map{&setup, sc.walk};
  const FixedPointResult fp = find_fixed_point(map, ReturnMap::project(walk.steps[19].q_plus, walk.steps[19].dq_plus));
  ASSERT_TRUE(fp.converged) << fp.message;
  EXPECT_LT(fp.spectral_radius, 1.0);  // measured 0.888
  // The walk reached the fixed point.
  EXPECT_LT((ReturnMap::project(walk.steps.back().q_plus, walk.steps.back().dq_plus) - fp.z).norm(), 1e-3);
}

TEST(WalkScenario, StrictLoaderReportsEveryProblemWithItsPath) {
  const YAML::Node y = YAML::Load(R"(
name: bad
uncertainty: sometimes
gait: {step_length_m: -0.3, colour: red}
controllers: [{kind: pid}]
walk: {steps: 10, speed: 3}
)");
  try {
    (void)walk_scenario_from_yaml(y, "bad.yaml");
    FAIL() << "should have thrown";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("uncertainty.base: must be 'paper' or 'none', got 'sometimes'"), std::string::npos) << m;
    EXPECT_NE(m.find("gait.colour: unknown key"), std::string::npos) << m;
    EXPECT_NE(m.find("controllers[0].kind: must be one of ctc, smc, hybrid_smc"), std::string::npos)
        << m;  // and any kind registered
    EXPECT_NE(m.find("walk.speed: unknown key"), std::string::npos) << m;
  }
  // The controller takes every key of a single-step controller, with the same paths.
  try {
    (void)walk_scenario_from_yaml(
        YAML::Load("controllers: [{kind: hybrid_smc, smc: {phi: x, sigma: -1, wnn: {nodes: 0}}}]"), "c.yaml");
    FAIL() << "should have thrown";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("controllers[0].smc.phi: must be a number"), std::string::npos) << m;
    EXPECT_NE(m.find("controllers[0].smc.sigma"), std::string::npos) << m;
    EXPECT_NE(m.find("controllers[0].smc.wnn.nodes: must lie in 1..256, got 0"), std::string::npos) << m;
  }
  // Range errors are reported too.
  EXPECT_THROW((void)walk_scenario_from_yaml(YAML::Load("gait: {step_length_m: -0.3}")), std::invalid_argument);
}

TEST(WalkScenario, ShippedScenariosLoad) {
  for (const char* f :
       {"/scenarios/walk.yaml", "/scenarios/walk_uncertain.yaml", "/scenarios/walk_uncertain_blend.yaml",
        "/scenarios/walk_learning.yaml", "/scenarios/rabbit_walk.yaml", "/scenarios/walk_double_support.yaml"}) {
    const WalkScenario sc = load_walk_scenario(std::string(BIPED_SOURCE_DIR) + f);
    EXPECT_GE(sc.walk.max_steps, 50);
    const std::string text = walk_scenario_to_yaml_text(sc);
    EXPECT_FALSE(text.empty());
  }
}

// The resolved scenario a run writes must load back to the same scenario
// (it used to write a disturbance key the loader rejected).
TEST(WalkScenario, ResolvedYamlRoundTrips) {
  for (const char* f : {"/scenarios/walk.yaml", "/scenarios/walk_uncertain.yaml", "clock"}) {
    const bool clock = std::string(f) == "clock";
    WalkScenario sc = load_walk_scenario(std::string(BIPED_SOURCE_DIR) + (clock ? "/scenarios/walk.yaml" : f));
    if (clock) {
      sc.reference = ReferenceKind::Clock;
      sc.clock_gait.period_s = 0.55;
      sc.name = "clock";
    }
    // Non-default values everywhere the writer has a key.
    sc.walk.event_tol_s = 1e-11;
    sc.walk.max_steps = 1;
    sc.controllers[0].params_as<SmcParams>().wnn.seed = 7;
    sc.uncertainty.disturbance[3].phase_rad = 0.25;
    sc.walk.post_impact_blend_tau = 0.25;
    sc.walk.stop_on_contact_violation = !clock;  // the clock gait pulls on the ground at its touchdown
    const WalkRun run = run_walk(sc);
    const std::filesystem::path dir =
        std::filesystem::path(::testing::TempDir()) / fmt::format("walk_roundtrip_{}", sc.name);
    (void)write_walk_results(dir, sc, run.result);
    const WalkScenario back = load_walk_scenario(dir / "scenario.resolved.yaml");
    EXPECT_EQ(walk_scenario_to_yaml_text(back), walk_scenario_to_yaml_text(sc)) << f;
    for (int i = 0; i < 5; ++i) {
      EXPECT_EQ(back.uncertainty.disturbance[i].amplitude, sc.uncertainty.disturbance[i].amplitude);
      EXPECT_EQ(back.uncertainty.disturbance[i].omega_radps, sc.uncertainty.disturbance[i].omega_radps);
      EXPECT_EQ(back.uncertainty.disturbance[i].phase_rad, sc.uncertainty.disturbance[i].phase_rad);
      EXPECT_EQ(back.uncertainty.mass_factor[i], sc.uncertainty.mass_factor[i]);
      EXPECT_EQ(back.uncertainty.length_factor[i], sc.uncertainty.length_factor[i]);
    }
    EXPECT_EQ(back.uncertainty.torso_mass_amplitude, sc.uncertainty.torso_mass_amplitude);
    EXPECT_EQ(back.phase_gait.hip_bob_m, sc.phase_gait.hip_bob_m);
    EXPECT_EQ(back.walk.event_tol_s, sc.walk.event_tol_s);
    EXPECT_EQ(back.walk.post_impact_blend_tau, 0.25);
    EXPECT_EQ(back.walk.stop_on_contact_violation, !clock);
    EXPECT_EQ(back.controllers[0].params_as<SmcParams>().wnn.seed, sc.controllers[0].params_as<SmcParams>().wnn.seed);
    EXPECT_EQ(back.reference, sc.reference);
    EXPECT_EQ(back.clock_gait.period_s, sc.clock_gait.period_s);
    EXPECT_EQ(back.controllers[0].kind, sc.controllers[0].kind);
    // The same scenario walks the same step.
    const WalkRun again = run_walk(back);
    ASSERT_EQ(again.result.steps.size(), run.result.steps.size());
    ASSERT_FALSE(run.result.steps.empty()) << f << ": " << run.result.reason;
    EXPECT_EQ(again.result.steps.back().dq_plus, run.result.steps.back().dq_plus);
    std::filesystem::remove_all(dir);
  }
  // A malformed disturbance row is reported with its path.
  try {
    (void)walk_scenario_from_yaml(YAML::Load("uncertainty: {disturbance: [{amplitude_Nm: x}, {}, {}, {}, {}]}"));
    FAIL() << "should have thrown";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("uncertainty.disturbance[0].amplitude_Nm: must be a number"),
              std::string::npos)
        << e.what();
  }
}

// The blend correction: at tau0 it cancels the output jump (y - c = 0 and
// d/dt (y - c) = 0), its tau-derivatives are exact, and it is zero, with zero
// first and second derivatives, from tau0 + width on.
TEST(Walking, PostImpactBlendValuesAndDerivatives) {
  OutputReference r;
  r.tau = -0.02;
  r.dtau = 2.3;
  r.hd = Vec4(0.3, -0.2, 0.1, 0.4);
  r.hd1 = Vec4(1.0, -0.5, 0.7, 0.2);
  Vec5 q, dq;
  q << -0.3, 0.35, -0.25, 0.05, 0.42;
  dq << 1.2, 0.4, 3.1, -2.2, 0.9;
  const double w = 0.3;
  const PostImpactBlend b = PostImpactBlend::start(r, q, dq, w);
  ASSERT_TRUE(b.active(r.tau));
  Vec4 c, c1, c2;
  b.at(r.tau, c, c1, c2);
  const Vec4 y0 = q.tail<4>() - r.hd, dy0 = dq.tail<4>() - r.hd1 * r.dtau;
  EXPECT_GT(y0.norm(), 0.05);
  EXPECT_GT(dy0.norm(), 1.0);
  EXPECT_LT((c - y0).norm(), 1e-15);
  EXPECT_LT((c1 * r.dtau - dy0).norm(), 1e-13);
  EXPECT_LT(c2.norm(), 1e-15);
  // The blended reference seen by the controller: zero output and output rate.
  OutputReference rb = r;
  b.apply(rb);
  EXPECT_LT((q.tail<4>() - rb.hd).norm(), 1e-15);
  EXPECT_LT((dq.tail<4>() - rb.hd1 * rb.dtau).norm(), 1e-13);
  // Exact derivatives inside the blend.
  const double e = 1e-6;
  for (double tau : {r.tau + 0.03, r.tau + 0.15, r.tau + 0.27}) {
    Vec4 p, p1, p2, m, m1, m2;
    b.at(tau, c, c1, c2);
    b.at(tau + e, p, p1, p2);
    b.at(tau - e, m, m1, m2);
    EXPECT_LT((c1 - (p - m) / (2 * e)).norm(), 1e-7 * (1 + c1.norm())) << tau;
    EXPECT_LT((c2 - (p1 - m1) / (2 * e)).norm(), 1e-5 * (1 + c2.norm())) << tau;
    EXPECT_GT(c.norm() + c1.norm(), 1e-6) << tau;  // not trivially zero
  }
  // C2 join at the end, nothing after it.
  // (c2 ~ 0.07 per 1e-4 of tau here: c2 is continuous, its slope is not)
  b.at(r.tau + w - 1e-7, c, c1, c2);
  EXPECT_LT(c.norm(), 1e-15);
  EXPECT_LT(c1.norm(), 1e-10);
  EXPECT_LT(c2.norm(), 1e-3);
  for (double tau : {r.tau + w, r.tau + w + 0.1, 1.0}) {
    EXPECT_FALSE(b.active(tau));
    b.at(tau, c, c1, c2);
    EXPECT_EQ(c.norm() + c1.norm() + c2.norm(), 0.0);
    OutputReference rr = r;
    rr.tau = tau;
    b.apply(rr);
    EXPECT_EQ(rr.hd, r.hd);
  }
  // Off: zero width, or no phase rate to divide by.
  EXPECT_FALSE(PostImpactBlend::start(r, q, dq, 0.0).active(r.tau));
  OutputReference still = r;
  still.dtau = 0.0;
  EXPECT_FALSE(PostImpactBlend::start(still, q, dq, w).active(r.tau));
}

WalkScenario shipped(const char* file) { return load_walk_scenario(std::string(BIPED_SOURCE_DIR) + file); }

// The paper's approach under the paper's uncertainty: the first sample after the
// first impact already asks the ground to pull (measured F_y ~ -875 N at step 1);
// the verdict names the step, the time and the value, and summary.json carries it.
TEST(Walking, ContactVerdictReportsTheFirstPostImpactViolation) {
  WalkScenario sc = shipped("/scenarios/walk_uncertain.yaml");
  ASSERT_EQ(sc.walk.post_impact_blend_tau, 0.0);
  sc.walk.max_steps = 3;
  const WalkRun run = run_walk(sc);
  ASSERT_EQ(run.result.status, WalkStatus::Completed) << run.result.reason;
  ASSERT_EQ(run.result.steps.size(), 3u);
  EXPECT_TRUE(run.result.steps[0].contact_valid);  // starts on the reference: no jump
  const StepStats& s1 = run.result.steps[1];
  EXPECT_FALSE(s1.contact_valid);
  EXPECT_EQ(s1.first_violation.step, 1);
  EXPECT_EQ(s1.first_violation.which, "normal_force");
  EXPECT_LT(s1.first_violation.value, -100.0);
  EXPECT_NEAR(s1.first_violation.t_s, s1.t_start_s, 1e-12);  // right at the impact
  EXPECT_GT(s1.time_normal_violated_s, 0.0);
  ASSERT_TRUE(run.result.unfinished.has_value());  // step 3's first sample
  EXPECT_EQ(run.result.unfinished->index, 3);
  const WalkContact c = run.result.contact();
  EXPECT_FALSE(c.valid);
  EXPECT_EQ(c.first_violation.step, 1);
  EXPECT_EQ(c.steps_with_violation, (std::vector<int>{1, 2, 3}));
  EXPECT_LT(c.min_normal_force_N, s1.first_violation.value + 1e-9);
  const auto j = walk_summary_json(sc, run.result);
  ASSERT_TRUE(j.contains("contact"));
  const auto& jc = j["contact"];
  EXPECT_FALSE(jc["contact_valid"].get<bool>());
  EXPECT_EQ(jc["first_violation"]["step"].get<int>(), 1);
  EXPECT_EQ(jc["first_violation"]["which"].get<std::string>(), "normal_force");
  EXPECT_DOUBLE_EQ(jc["first_violation"]["t_s"].get<double>(), s1.first_violation.t_s);
  EXPECT_DOUBLE_EQ(jc["min_normal_force_N"].get<double>(), c.min_normal_force_N);
  for (const char* k : {"mu", "max_normal_force_N", "max_friction_ratio", "time_normal_violated_s",
                        "time_friction_violated_s", "steps_with_violation_count"})
    EXPECT_TRUE(jc.contains(k)) << k;
  EXPECT_EQ(jc["steps_with_violation_count"].get<int>(), 3);
  ASSERT_EQ(jc["per_step"].size(), 4u);
  EXPECT_TRUE(jc["per_step"][0]["contact_valid"].get<bool>());
  EXPECT_FALSE(jc["per_step"][3]["finished"].get<bool>());
  EXPECT_NE(walk_contact_verdict(run.result, sc.walk.mu).find("VIOLATED in 3 of 4 step(s), first at step 1"),
            std::string::npos)
      << walk_contact_verdict(run.result, sc.walk.mu);
}

// The remedy: the shipped blend scenario (paper uncertainty, hybrid SMC, blend
// over 0.4 of the phase) keeps the stance foot in contact for all 50 steps.
TEST(Walking, PostImpactBlendKeepsContactFor50StepsUnderPaperUncertainty) {
  WalkScenario sc = shipped("/scenarios/walk_uncertain_blend.yaml");
  ASSERT_EQ(sc.uncertainty_preset, "paper");
  ASSERT_EQ(sc.controllers.at(0).kind, "hybrid_smc");
  ASSERT_GT(sc.walk.post_impact_blend_tau, 0.0);
  sc.walk.record = false;
  const WalkRun run = run_walk(sc);
  ASSERT_EQ(run.result.status, WalkStatus::Completed) << run.result.reason;
  ASSERT_EQ(run.result.steps.size(), 50u);
  const WalkContact c = run.result.contact();
  EXPECT_TRUE(c.valid) << walk_contact_verdict(run.result, sc.walk.mu);
  EXPECT_GT(c.min_normal_force_N, 100.0);       // measured 286.8 N
  EXPECT_LT(c.max_friction_ratio, sc.walk.mu);  // measured 0.502
  for (const auto& s : run.result.steps) {
    EXPECT_TRUE(s.impact_valid) << s.impact_problem;
    EXPECT_TRUE(s.contact_valid) << "step " << s.index;
    EXPECT_NEAR(s.length_m, 0.33, 5e-3);
  }
}

// walk.stop_on_contact_violation: the paper's approach ends in step 1 (right
// after the first impact) with status contact_lost, the reason naming the step,
// time and value, and everything up to there kept: sample for sample a prefix of
// the same walk without the option.
TEST(Walking, StopOnContactViolationEndsThePaperApproachAtStep1) {
  for (const char* file : {"/scenarios/walk_uncertain.yaml", "/scenarios/walk.yaml"}) {
    WalkScenario sc = shipped(file);
    ASSERT_EQ(sc.walk.post_impact_blend_tau, 0.0);
    ASSERT_FALSE(sc.walk.stop_on_contact_violation);  // default: report only
    const bool nominal = std::string(file) == "/scenarios/walk.yaml";
    if (nominal) set_walk_controller_kind(sc, "ctc");  // the nominal CTC loses it by slipping
    sc.walk.max_steps = 2;
    const WalkRun ref = run_walk(sc);
    ASSERT_EQ(ref.result.status, WalkStatus::Completed) << file;
    sc.walk.max_steps = 50;
    sc.walk.stop_on_contact_violation = true;
    const WalkRun run = run_walk(sc);
    const WalkResult& r = run.result;
    ASSERT_EQ(r.status, WalkStatus::ContactLost) << file << ": " << r.reason;
    EXPECT_STREQ(to_string(r.status), "contact_lost");
    EXPECT_FALSE(r.ok());
    ASSERT_EQ(r.steps.size(), 1u) << file;  // step 0 (starts on the reference) finished, valid
    EXPECT_TRUE(r.steps[0].contact_valid);
    ASSERT_TRUE(r.unfinished.has_value());
    const ContactViolation& v = r.unfinished->first_violation;
    EXPECT_EQ(v.step, 1);
    EXPECT_EQ(v.t_s, ref.result.steps[1].first_violation.t_s);  // the first violation of the unstopped walk
    EXPECT_EQ(r.end_time_s, v.t_s);
    EXPECT_NE(r.reason.find(fmt::format("t = {:.6f} s", v.t_s)), std::string::npos) << r.reason;
    EXPECT_NE(r.reason.find("step 1"), std::string::npos) << r.reason;
    EXPECT_EQ(v.which, nominal ? "friction_ratio" : "normal_force") << file;
    if (v.which == "normal_force") {
      EXPECT_LT(v.value, 0.0);
      EXPECT_NE(r.reason.find(fmt::format("F_y = {:.1f} N", v.value)), std::string::npos) << r.reason;
    } else {
      EXPECT_GT(v.value, sc.walk.mu);
      EXPECT_NE(r.reason.find(fmt::format("|F_x|/F_y = {:.3f}", v.value)), std::string::npos) << r.reason;
    }
    // Everything recorded up to the violation is kept, sample for sample.
    ASSERT_FALSE(r.rows.empty());
    EXPECT_EQ(r.rows.back().t, v.t_s);
    ASSERT_LT(r.rows.size(), ref.result.rows.size());
    for (std::size_t i = 0; i < r.rows.size(); ++i) {
      ASSERT_EQ(r.rows[i].t, ref.result.rows[i].t) << i;
      ASSERT_EQ(r.rows[i].grf, ref.result.rows[i].grf) << i;
    }
    EXPECT_EQ(r.steps[0].dq_plus, ref.result.steps[0].dq_plus);
    EXPECT_EQ(r.steps[0].min_normal_force_N, ref.result.steps[0].min_normal_force_N);
    const auto j = walk_summary_json(sc, r);
    EXPECT_EQ(j["status"].get<std::string>(), "contact_lost");
    EXPECT_EQ(j["reason"].get<std::string>(), r.reason);
    EXPECT_EQ(j["steps"].get<int>(), 1);
    EXPECT_EQ(j["contact"]["first_violation"]["step"].get<int>(), 1);
    EXPECT_FALSE(j["contact"]["contact_valid"].get<bool>());
    EXPECT_EQ(j["contact"]["per_step"].size(), 2u);  // step 0 and the unfinished step 1
  }
}

// With the post-impact blend the contact holds, so the option never fires: 50
// steps under the paper's uncertainty complete.
// A walk that ends on an invalid impact (friction too low for the impulse):
// the step that ended in it is in `steps`, nothing is left in progress, and the
// contact verdict counts that step once.
TEST(Walking, InvalidImpactEndsTheWalkWithoutAnUnfinishedStep) {
  WalkScenario sc = nominal("ctc", 5);
  sc.walk.mu = 0.01;  // the impulse's |F_x| / F_y is ~0.1: every impact slips
  const WalkRun run = run_walk(sc);
  const WalkResult& r = run.result;
  ASSERT_EQ(r.status, WalkStatus::InvalidImpact) << r.reason;
  ASSERT_EQ(r.steps.size(), 1u);
  EXPECT_FALSE(r.steps[0].impact_valid);
  // The reason says why (it was once empty: the step was cleared before it was formatted).
  EXPECT_NE(r.reason.find("(step 0): landing foot would slip: |F_x| / F_y = "), std::string::npos) << r.reason;
  EXPECT_EQ(r.reason.substr(r.reason.find("(step 0): ") + 10), r.steps[0].impact_problem);
  EXPECT_FALSE(r.unfinished.has_value());
  const WalkContact c = r.contact();
  for (std::size_t k = 1; k < c.steps_with_violation.size(); ++k)
    EXPECT_NE(c.steps_with_violation[k], c.steps_with_violation[k - 1]) << "a step counted twice";
}

// More steps than walk.max_time_s allows: the walk ends at the time limit and
// says so (it used to end there with status "completed").
TEST(Walking, RunningOutOfTimeBeforeTheLastStepIsNotCompleted) {
  WalkScenario sc = nominal("ctc", 20);
  sc.walk.max_time_s = 2.0;  // steps last ~0.5 s: about 4 of the 20 fit
  sc.walk.record = false;
  const WalkRun run = run_walk(sc);
  const WalkResult& r = run.result;
  ASSERT_EQ(r.status, WalkStatus::TimeLimit) << r.reason;
  EXPECT_FALSE(r.ok());
  EXPECT_LT(r.steps.size(), 20u);
  EXPECT_NE(r.reason.find("max_time_s"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find(fmt::format("after {} of 20 steps", r.steps.size())), std::string::npos) << r.reason;
  EXPECT_STREQ(to_string(r.status), "time_limit");
}

TEST(Walking, StopOnContactViolationLetsTheBlendedWalkComplete50Steps) {
  WalkScenario sc = shipped("/scenarios/walk_uncertain_blend.yaml");
  ASSERT_EQ(sc.walk.post_impact_blend_tau, 0.4);
  sc.walk.stop_on_contact_violation = true;
  sc.walk.record = false;
  const WalkRun run = run_walk(sc);
  ASSERT_EQ(run.result.status, WalkStatus::Completed) << run.result.reason;
  EXPECT_EQ(run.result.steps.size(), 50u);
  EXPECT_TRUE(run.result.contact().valid) << walk_contact_verdict(run.result, sc.walk.mu);
}

TEST(WalkScenario, StopOnContactViolationKeyIsChecked) {
  EXPECT_FALSE(walk_scenario_from_yaml(YAML::Load("walk: {steps: 3}")).walk.stop_on_contact_violation);
  EXPECT_TRUE(
      walk_scenario_from_yaml(YAML::Load("walk: {stop_on_contact_violation: true}")).walk.stop_on_contact_violation);
  try {
    (void)walk_scenario_from_yaml(YAML::Load("walk: {stop_on_contact_violation: maybe}"));
    FAIL() << "should have thrown";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("walk.stop_on_contact_violation: must be true or false"), std::string::npos)
        << e.what();
  }
}

TEST(WalkScenario, PostImpactBlendKeyIsChecked) {
  EXPECT_EQ(walk_scenario_from_yaml(YAML::Load("walk: {post_impact_blend_tau: 0.4}")).walk.post_impact_blend_tau, 0.4);
  for (const char* bad : {"walk: {post_impact_blend_tau: -0.1}", "walk: {post_impact_blend_tau: 1.5}",
                          "walk: {post_impact_blend_tau: soft}"}) {
    try {
      (void)walk_scenario_from_yaml(YAML::Load(bad));
      FAIL() << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("walk.post_impact_blend_tau: must be"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace biped
