// Walking in sampled mode (walk.mode: sampled) and with sensors: the control
// samples stay on one clock across the touchdowns (the rest of the sample a
// touchdown falls in runs under the held torque, relabelled by the leg
// exchange); a delay of one sample and an encoder of 2^12 counts per revolution
// give the controller exactly what is specified, across an impact too (the
// sensors' history relabelled); a walking campaign's sensor noise is the same
// on any thread count; the scenario's checks name the keys.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "biped/campaign/campaign.hpp"
#include "biped/scenario/walk_scenario.hpp"

namespace biped {
namespace {

constexpr double kDt = 1e-3;

// What the controller was given at each of its samples.
class Recorder final : public Controller {
 public:
  struct Seen {
    double t_ref;
    Vec5 q, dq;
  };
  explicit Recorder(const Controller& c) : c_(c) {}
  std::string name() const override { return c_.name(); }
  int state_size() const override { return c_.state_size(); }
  void initial_state(std::span<double> x) const override { c_.initial_state(x); }
  void reset_at_impact(std::span<double> x) const override { c_.reset_at_impact(x); }
  void compute(const ControlContext& ctx, std::span<const double> x, ControlOutput& out,
               std::span<double> dx) const override {
    c_.compute(ctx, x, out, dx);
    seen.push_back({ctx.t, *ctx.q, *ctx.dq});
  }
  std::unique_ptr<Controller> clone() const override { return std::make_unique<Recorder>(c_); }
  mutable std::vector<Seen> seen;

 private:
  const Controller& c_;
};

WalkScenario sampled_walk(int steps) {
  WalkScenario sc = load_walk_scenario(std::string(BIPED_SOURCE_DIR) + "/scenarios/walk_uncertain_blend.yaml");
  sc.controllers = {sc.controllers.at(0)};
  sc.walk.sim.mode = SimMode::Sampled;
  sc.walk.max_steps = steps;
  sc.walk.record = true;
  sc.walk.record_every = 1;
  return sc;
}

struct SampledWalk {
  WalkResult result;
  std::vector<Recorder::Seen> seen;
  std::vector<std::size_t> sample_rows;  // the rows of the control samples (on the clock's grid), in order
};

SampledWalk walk_recorded(const WalkScenario& sc) {
  const WalkRig rig(sc);
  WalkSetup setup = rig.setup();
  const Recorder rec(*rig.controller);
  setup.controller = &rec;
  Vec5 q0, dq0;
  initial_state_for_walk(setup, sc.initial_phase_rate_per_s, q0, dq0);
  SampledWalk w{simulate_walk(setup, q0, dq0, sc.walk), rec.seen, {}};
  for (std::size_t i = 0; i < w.result.rows.size(); ++i) {
    const double k = w.result.rows[i].t / kDt;
    if (std::abs(k - std::round(k)) < 1e-6) w.sample_rows.push_back(i);
  }
  return w;
}

// The leg exchange written out (model/impact.hpp): q0+ = q0 - q1 - q2 - q3 + q4, q1+ = q4, q2+ = -q3, q3+ = -q2, q4+ = q1.
Vec5 exchanged(const Vec5& q) {
  Vec5 p;
  p << q[0] - q[1] - q[2] - q[3] + q[4], q[4], -q[3], -q[2], q[1];
  return p;
}

// Sample k of the run: the rows on the grid are the controller's samples, one dt apart, across the impacts.
TEST(WalkSampled, ControlSamplesStayOnOneClockAndTheTorqueIsHeldThroughTheImpact) {
  const SampledWalk w = walk_recorded(sampled_walk(3));
  ASSERT_EQ(w.result.status, WalkStatus::Completed) << w.result.reason;
  ASSERT_EQ(w.result.steps.size(), 3u);
  ASSERT_EQ(w.seen.size(), w.sample_rows.size());
  for (std::size_t j = 1; j < w.sample_rows.size(); ++j) {
    const double k0 = std::round(w.result.rows[w.sample_rows[j - 1]].t / kDt);
    const double k1 = std::round(w.result.rows[w.sample_rows[j]].t / kDt);
    ASSERT_EQ(k1 - k0, 1.0) << "sample " << j << " at t = " << w.result.rows[w.sample_rows[j]].t;
  }
  // Each touchdown: its row (the step ending) and the row after the impact (the next step) lie between two samples;
  // both hold the last sample's torque, the second in the new step's labels.
  int touchdowns = 0;
  for (std::size_t i = 1; i + 1 < w.result.rows.size(); ++i) {
    const WalkRow &before = w.result.rows[i], &after = w.result.rows[i + 1];
    if (after.step != before.step + 1) continue;
    ++touchdowns;
    const WalkRow& last_sample = w.result.rows[i - 1];
    EXPECT_EQ(before.t, after.t);
    EXPECT_GT(before.t, last_sample.t);
    EXPECT_LT(before.t - last_sample.t, kDt);
    EXPECT_EQ(before.u, last_sample.u);
    EXPECT_EQ(after.u[0], before.u[3]);
    EXPECT_EQ(after.u[1], -before.u[2]);
    EXPECT_EQ(after.u[2], -before.u[1]);
    EXPECT_EQ(after.u[3], before.u[0]);
    if (i + 2 == w.result.rows.size()) continue;  // the last touchdown ends the walk
    // The next row is the next sample, on the grid.
    const double k = w.result.rows[i + 2].t / kDt;
    EXPECT_NEAR(k, std::round(k), 1e-6);
    EXPECT_NEAR(w.result.rows[i + 2].t - last_sample.t, kDt, 1e-12);
    EXPECT_LT(w.result.rows[i + 2].tau, 0.2);  // without delay the controller is in the new step at once
  }
  EXPECT_EQ(touchdowns, 3);
}

// A delay of one sample: the controller sees the truth of the sample before, and
// its touchdown as late (the contact is sensed too). At the first sample after an
// impact it still reads, in the last step's labels, the pre-impact state and tracks
// the last step's phase; at the next it reads the post-impact truth in the new labels.
TEST(WalkSampled, ADelayOfOneSampleDelaysTheControllersTouchdownByOneSample) {
  WalkScenario sc = sampled_walk(3);
  sc.walk.sim.sensing.delay_s = kDt;
  const SampledWalk w = walk_recorded(sc);
  ASSERT_EQ(w.result.status, WalkStatus::Completed) << w.result.reason;
  ASSERT_EQ(w.seen.size(), w.sample_rows.size());
  EXPECT_EQ(w.seen[0].q, w.result.rows[0].q);  // before t = d: the initial state
  int lagged = 0;
  for (std::size_t j = 1; j + 1 < w.seen.size(); ++j) {
    const WalkRow &prev = w.result.rows[w.sample_rows[j - 1]], &now = w.result.rows[w.sample_rows[j]];
    // The post-impact truth goes through the leg exchange twice (in, then back): q0 to rounding.
    for (int i = 1; i < 5; ++i) {
      EXPECT_EQ(w.seen[j].q[i], prev.q[i]) << j << " " << i;
      EXPECT_EQ(w.seen[j].dq[i], prev.dq[i]) << j << " " << i;
    }
    EXPECT_NEAR(w.seen[j].q[0], prev.q[0], 1e-15);
    EXPECT_NEAR(w.seen[j].dq[0], prev.dq[0], 1e-13);
    if (now.step == prev.step) continue;
    ++lagged;
    EXPECT_NE(w.seen[j].q[1], exchanged(prev.q)[1]);  // not the new labels yet
    EXPECT_GT(now.tau, 0.9) << "the last step's phase";
    const WalkRow& next = w.result.rows[w.sample_rows[j + 1]];
    EXPECT_EQ(next.step, now.step);
    EXPECT_LT(next.tau, 0.2) << "the new step's phase";
  }
  EXPECT_EQ(lagged, 2);  // the third touchdown ends the walk
}

// 2^12 counts per revolution on every coordinate: delta round(q / delta) of the truth at the sample.
TEST(WalkSampled, AnEncoderOf4096CountsRoundsTheTruthToTheNearestCount) {
  WalkScenario sc = sampled_walk(2);
  sc.walk.sim.sensing.counts_per_rev = Vec5::Constant(4096);
  const SampledWalk w = walk_recorded(sc);
  ASSERT_EQ(w.result.status, WalkStatus::Completed) << w.result.reason;
  ASSERT_EQ(w.seen.size(), w.sample_rows.size());
  const double delta = 2.0 * std::numbers::pi / 4096.0;
  double largest = 0.0;
  for (std::size_t j = 0; j < w.seen.size(); ++j) {
    const WalkRow& r = w.result.rows[w.sample_rows[j]];
    for (int i = 0; i < 5; ++i) {
      EXPECT_EQ(w.seen[j].q[i], delta * std::round(r.q[i] / delta)) << j << " " << i;
      largest = std::max(largest, std::abs(w.seen[j].q[i] - r.q[i]));
    }
    EXPECT_EQ(w.seen[j].dq, r.dq);
  }
  EXPECT_LE(largest, 0.5 * delta + 1e-15);
  EXPECT_GT(largest, 0.4 * delta);  // the rounding really acts
}

TEST(WalkSampled, ACampaignsSensorNoiseIsTheSameOnAnyThreadCount) {
  const char* kFile = R"(
name: walk_noise_test
campaign: {runs: 3, seed: 4}
uncertainty: {base: paper, mass_factor: [{uniform: [1.5, 2.5]}, 2, 1, 2, 2]}
gait: {kind: phase}
controllers: [{kind: smc}]
walk: {steps: 2, max_time_s: 5, post_impact_blend_tau: 0.4, mode: sampled}
sensing: {q_noise_std_rad: 1e-4, dq_source: difference, dq_cutoff_hz: 100}
)";
  const campaign::Campaign c = campaign::campaign_from_yaml(YAML::Load(kFile), "n.yaml");
  ASSERT_TRUE(c.walking);
  std::vector<std::string> one, two;
  for (auto [threads, out] : {std::pair{1u, &one}, std::pair{2u, &two}}) {
    campaign::RunOptions o;
    o.threads = threads;
    std::vector<campaign::SampleRow> rows;
    o.on_row = [&](const campaign::SampleRow& r) { rows.push_back(r); };
    (void)campaign::run_campaign(c, o);
    std::sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.index < b.index; });
    for (const auto& r : rows) out->push_back(fmt::format("{} {}", r.index, r.controllers[0].metrics[2]));
  }
  EXPECT_EQ(one, two);
  // Each robot has its own noise: the seeds differ, and a walk differs from the same robot without noise.
  EXPECT_NE(campaign::sample_walk_scenario(c, 0).walk.sim.noise_seed,
            campaign::sample_walk_scenario(c, 1).walk.sim.noise_seed);
  WalkScenario quiet = campaign::sample_walk_scenario(c, 0);
  const WalkResult noisy = run_walk(quiet).result;
  quiet.walk.sim.sensing = SensingOptions{};
  EXPECT_NE(noisy.end_time_s, run_walk(quiet).result.end_time_s);
}

std::string problems_of(const char* yaml) {
  try {
    (void)walk_scenario_from_yaml(YAML::Load(yaml), "w.yaml");
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(WalkSampled, TheScenarioChecksNameTheKeys) {
  EXPECT_NE(problems_of("gait: {kind: phase}\nsensing: {delay_s: 0.001}\n")
                .find("sensing: needs walk.mode: sampled with walk.integrator: rk4"),
            std::string::npos);
  EXPECT_NE(problems_of("gait: {kind: phase}\nwalk: {substeps: 4}\n").find("walk.substeps: needs mode sampled"),
            std::string::npos);
  EXPECT_NE(problems_of("gait: {kind: phase, double_support_fraction: 0.1}\nwalk: {mode: sampled}\n")
                .find("walk.mode: sampled needs gait.double_support_fraction = 0"),
            std::string::npos);
  EXPECT_NE(problems_of("gait: {kind: phase}\nwalk: {mode: sampled}\nsensing: {delay_s: 0.0015}\n")
                .find("sensing.delay_s: must be a whole multiple of the sample time walk.dt_s"),
            std::string::npos);
  EXPECT_EQ(problems_of("gait: {kind: phase}\nwalk: {mode: sampled, substeps: 4}\nsensing: {delay_s: 0.002}\n"), "");
}

}  // namespace
}  // namespace biped
