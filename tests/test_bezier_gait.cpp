// The Bezier gait kind (gait/bezier_gait.hpp): the polynomial and its exact
// derivatives, the phase variable, the surface's state, the fit to a phase gait,
// its walking scenario keys and walks with the registered controllers.
#include <gtest/gtest.h>

#include <yaml-cpp/yaml.h>

#include "biped/gait/bezier_fit.hpp"
#include "biped/io/yaml_read.hpp"
#include "biped/scenario/walk_scenario.hpp"

namespace biped {
namespace {

BezierGaitParams sample_params() {
  BezierGaitParams p;
  p.phase_c << 1.0, -0.48, 0.0, 0.0, 0.0;
  p.theta_plus_rad = -0.21;
  p.theta_minus_rad = 0.23;
  p.coefficients[0] = {0.3, 0.1, 0.5, -0.2, 0.4, 0.25};
  p.coefficients[1] = {-0.1, 0.2, 0.0, 0.3, -0.3, 0.1};
  p.coefficients[2] = {2.9, 3.1, 3.0, 3.3, 3.2, 3.05};
  p.coefficients[3] = {0.2, 0.6, 0.9, 0.7, 0.3, 0.1};
  return p;
}

TEST(BezierGait, EndpointsAndDerivativesMatchFiniteDifferences) {
  const BezierGait g(sample_params());
  const auto& a = g.params().coefficients;
  const int M = g.params().degree();
  const BezierSample s0 = g.at(0.0), s1 = g.at(1.0);
  for (int j = 0; j < 4; ++j) {
    // h(0) = alpha_0, h(1) = alpha_M, h'(0) = M (alpha_1 - alpha_0), h'(1) = M (alpha_M - alpha_{M-1}).
    EXPECT_NEAR(s0.h[j], a[j][0], 1e-15);
    EXPECT_NEAR(s1.h[j], a[j][M], 1e-15);
    EXPECT_NEAR(s0.h1[j], M * (a[j][1] - a[j][0]), 1e-13);
    EXPECT_NEAR(s1.h1[j], M * (a[j][M] - a[j][M - 1]), 1e-13);
    EXPECT_NEAR(s0.h2[j], M * (M - 1) * (a[j][2] - 2 * a[j][1] + a[j][0]), 1e-12);
  }
  const double h = 1e-5;
  for (double s : {-0.1, 0.0, 0.2, 0.5, 0.83, 1.0, 1.15}) {
    const BezierSample c = g.at(s), p = g.at(s + h), m = g.at(s - h);
    EXPECT_LT((c.h1 - (p.h - m.h) / (2 * h)).norm(), 1e-8) << s;
    EXPECT_LT((c.h2 - (p.h1 - m.h1) / (2 * h)).norm(), 1e-7) << s;
  }
  // The power form of a Bernstein polynomial, independently: h(s) = sum_k alpha_k C(M,k) s^k (1-s)^(M-k).
  const double s = 0.37;
  double ref = 0.0, binom = 1.0;
  for (int k = 0; k <= M; ++k) {
    ref += a[0][k] * binom * std::pow(s, k) * std::pow(1 - s, M - k);
    binom = binom * (M - k) / (k + 1);
  }
  EXPECT_NEAR(g.at(s).h[0], ref, 1e-14);
}

TEST(BezierGait, StateOnTheSurfaceHasItsPhaseAndRate) {
  const BezierGait g(sample_params());
  for (double s : {0.0, 0.3, 1.0}) {
    Vec5 q, dq;
    g.state_at(s, 1.7, q, dq);
    const BezierPhase ph = g.phase_of(q, dq);
    EXPECT_NEAR(ph.s, s, 1e-14);
    EXPECT_NEAR(ph.ds, 1.7, 1e-13);
    EXPECT_LT((q.tail<4>() - g.at(s).h).norm(), 1e-15);
    EXPECT_LT((dq.tail<4>() - 1.7 * g.at(s).h1).norm(), 1e-14);
  }
}

TEST(BezierGait, FitToThePhaseGaitFollowsIt) {
  const ModelParams mp = ModelParams::paper();
  PhaseGaitParams pg;
  pg.hip_height_m = 0.58;
  pg.clearance_m = 0.08;
  const PhaseGait phase(pg, mp);
  const BezierGait g(fit_bezier(phase, stance_leg_phase(mp), 8));
  double worst = 0.0;
  for (int i = 0; i <= 100; ++i) {
    const PhaseSample p = phase.at(i / 100.0);
    const BezierPhase ph = g.phase_of(p.q, p.dq_dtau);
    worst = std::max(worst, (g.at(ph.s).h - p.q.tail<4>()).lpNorm<Eigen::Infinity>());
  }
  EXPECT_LT(worst, 2e-3);
  EXPECT_THROW(fit_bezier(phase, stance_leg_phase(mp), 0), std::invalid_argument);
}

const char* kBezierWalk = R"(
model: paper
gait:
  kind: bezier
  phase: {c: [1, -0.476, 0, 0, 0], theta_plus_rad: -0.2, theta_minus_rad: 0.2}
  coefficients:
    q1: [0.3, 0.2, 0.4]
    q2: [0.1, 0.0, -0.1]
    q3: [3.0, 3.1, 3.2]
    q4: [0.2, 0.5, 0.2]
walk: {steps: 1}
)";

std::string load_error(const std::string& text) {
  try {
    walk_scenario_from_yaml(YAML::Load(text), "f.yaml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(BezierGait, ScenarioKeysAreStrictAndNamed) {
  const WalkScenario sc = walk_scenario_from_yaml(YAML::Load(kBezierWalk), "f.yaml");
  ASSERT_EQ(sc.reference, ReferenceKind::Bezier);
  EXPECT_EQ(sc.bezier_gait.degree(), 2);
  EXPECT_DOUBLE_EQ(sc.bezier_gait.phase_c[1], -0.476);
  // The resolved dump reads back to the same gait.
  const WalkScenario back = walk_scenario_from_yaml(YAML::Load(walk_scenario_to_yaml_text(sc)), "dump");
  EXPECT_EQ(back.bezier_gait.coefficients[3], sc.bezier_gait.coefficients[3]);
  EXPECT_TRUE(is_walking_scenario(YAML::Load(kBezierWalk)));

  auto with = [](const std::string& from, const std::string& to) {
    std::string t = kBezierWalk;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  std::string e = load_error(with("q4: [0.2, 0.5, 0.2]", "q4: [0.2, 0.5]"));
  EXPECT_NE(e.find("gait.coefficients.q4"), std::string::npos) << e;
  EXPECT_NE(e.find("as many coefficients as q1 (3), got 2"), std::string::npos) << e;
  e = load_error(with("c: [1,", "c: [0,"));
  EXPECT_NE(e.find("gait.phase.c"), std::string::npos) << e;
  e = load_error(with("theta_minus_rad: 0.2", "theta_minus_rad: -0.2"));
  EXPECT_NE(e.find("gait.phase.theta_minus_rad"), std::string::npos) << e;
  e = load_error(with("kind: bezier", "kind: bezier\n  step_length_m: 0.3"));
  EXPECT_NE(e.find("gait.step_length_m"), std::string::npos) << e;
  e = load_error(with("q2: [0.1, 0.0, -0.1]", "q2: [0.1, 0.0, x]"));
  EXPECT_NE(e.find("gait.coefficients.q2[2]"), std::string::npos) << e;
  e = load_error(with("    q3: [3.0, 3.1, 3.2]\n", ""));
  EXPECT_NE(e.find("gait.coefficients.q3"), std::string::npos) << e;
  e = load_error(with("c: [1, -0.476, 0, 0, 0]", "c: [1, -0.476, 0, 0]"));
  EXPECT_NE(e.find("gait.phase.c"), std::string::npos) << e;
}

}  // namespace
}  // namespace biped
