// sim.integrator: cvode_bdf (sim/adaptive.hpp, src/sim/stepper_adaptive.cpp):
// its error against a tight-tolerance reference shrinking with rtol, a joint
// limit located to 1e-12 s against a bisection on the integrator's own dense
// output (and, looser, on a fine RK4), a non-finite closed loop located at the
// time it starts, sampled mode against RK4 with fine substeps, the walker's Event
// hook, the step bound, and the defaults: RK4 untouched whatever the adaptive
// keys say. The independent twin (a plain step-doubling RK4) is
// tests/test_adaptive_twin.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "biped/scenario/scenario_yaml.hpp"
#include "biped/sim/batch.hpp"
#include "biped/sim/scenario.hpp"
#include "biped/sim/stepper.hpp"
#include "support.hpp"

namespace biped {
namespace {

using test_support::report;

// The paper's robots and reference with one controller (classical SMC at phi unless given).
struct Rig {
  explicit Rig(double phi = 0.1, const char* kind = "smc") {
    SmcParams p = std::string(kind) == "hybrid_smc" ? SmcParams::paper_hybrid() : SmcParams::classical();
    p.phi = phi;
    controller = std::string(kind) == "ctc" ? ControllerSpec::make("ctc", "ctc", CtcParams{}).build()
                                            : ControllerSpec::make("smc", kind, p).build();
  }
  RunResult run(const SimOptions& opt) const {
    return simulate({&nominal, &plant, &gait, controller.get()}, initial_state_on_reference(gait), opt);
  }
  Scenario sc = Scenario::paper();
  Model nominal{sc.model};
  TruePlant plant{sc.model, sc.uncertainty};
  ClockGait gait{sc.gait, sc.model};
  std::unique_ptr<Controller> controller;
};

SimOptions bdf(double rtol, double atol) {
  SimOptions o;
  o.integrator = Integrator::CvodeBdf;
  o.rtol = rtol;
  o.atol = atol;
  return o;
}

// max_k |q_i(t_k) - q_ref,i(t_k)| over the joints of [first, last] and the grid.
double max_deviation(const RunResult& a, const RunResult& ref, int first = 0, int last = 4) {
  EXPECT_EQ(a.trajectory.size(), ref.trajectory.size());
  double d = 0.0;
  for (std::size_t k = 0; k < std::min(a.trajectory.size(), ref.trajectory.size()); ++k) {
    EXPECT_EQ(a.trajectory.samples[k].t, ref.trajectory.samples[k].t);
    for (int i = first; i <= last; ++i)
      d = std::max(d, std::abs(a.trajectory.samples[k].q[i] - ref.trajectory.samples[k].q[i]));
  }
  return d;
}

// The grid is the output: every sample at t_k = k dt_s exactly, as RK4's.
TEST(Adaptive, SamplesOnTheFixedGridAndCountsItsOwnSteps) {
  const Rig rig;
  const RunResult r = rig.run(bdf(1e-10, 1e-12));
  ASSERT_TRUE(r.ok()) << r.reason;
  ASSERT_EQ(r.trajectory.size(), 601u);
  for (std::size_t k = 0; k < r.trajectory.size(); ++k)
    ASSERT_EQ(r.trajectory.samples[k].t, static_cast<double>(k) * 1e-3) << k;
  EXPECT_EQ(r.steps, 600u);  // grid steps, as under RK4
  EXPECT_EQ(r.integrator, Integrator::CvodeBdf);
  report("cvode_bdf steps, paper SMC, rtol 1e-10", static_cast<double>(r.integrator_stats.steps));
  EXPECT_GT(r.integrator_stats.steps, 100u);
  EXPECT_LT(r.integrator_stats.steps, 5000u);
  EXPECT_GE(r.integrator_stats.rhs_evaluations, r.integrator_stats.steps);
  EXPECT_TRUE(std::isnan(r.event_time_s));
}

// Error against a tight-tolerance reference (rtol 1e-12) shrinks with rtol, on
// the paper's plant (Phi = 0.1) and on the stiff thin layer (Phi = 1e-4).
// Measured (q1..q4): Phi = 0.1: 3.5e-9, 5.0e-11 at rtol 1e-8, 1e-10; Phi = 1e-4: 8.0e-9, 3.5e-11.
TEST(Adaptive, ErrorShrinksWithTheTolerance) {
  for (const double phi : {0.1, 1e-4}) {
    SCOPED_TRACE(phi);
    const Rig rig(phi);
    const RunResult ref = rig.run(bdf(1e-12, 1e-14));
    ASSERT_TRUE(ref.ok()) << ref.reason;
    double last = std::numeric_limits<double>::infinity();
    for (const double rtol : {1e-6, 1e-8, 1e-10}) {
      const RunResult r = rig.run(bdf(rtol, 1e-2 * rtol));
      ASSERT_TRUE(r.ok()) << r.reason;
      const double err = max_deviation(r, ref, 1, 4);
      report("phi " + std::to_string(phi) + " rtol " + std::to_string(rtol) + ": max |q1..4 - ref|", err);
      EXPECT_LT(err, last / 5.0);
      last = err;
    }
    EXPECT_LT(last, 5e-10);
    // The tracking error the tables report is converged to 3 digits at rtol 1e-10 (measured: 1.7e-4 relative).
    const RunResult r = rig.run(bdf(1e-10, 1e-12));
    for (int l = 0; l < 4; ++l)
      EXPECT_NEAR(r.metrics.max_abs_error[l], ref.metrics.max_abs_error[l], 1e-3 * ref.metrics.max_abs_error[l]);
  }
}

// The closed loop of the stepper as an OdeSystem (no events): the reference
// solution the bisections below run on.
struct LoopOde final : OdeSystem {
  explicit LoopOde(ClosedLoopStepper& s) : st(s) {}
  bool rhs(double t, std::span<const double> y, std::span<double> dy) override {
    Vec5 q, dq;
    for (int i = 0; i < 5; ++i) q[i] = y[static_cast<std::size_t>(i)], dq[i] = y[static_cast<std::size_t>(5 + i)];
    const Vec5 a = st.derivative(t, q, dq, y.subspan(10), dy.subspan(10));
    for (int i = 0; i < 5; ++i) dy[static_cast<std::size_t>(i)] = dq[i], dy[static_cast<std::size_t>(5 + i)] = a[i];
    return true;
  }
  ClosedLoopStepper& st;
};

// Bisection of [a, b] (g(a) >= 0 > g(b)) to width 1e-15 s.
template <typename G>
double bisect(double a, double b, G g) {
  while (b - a > 1e-15) {
    const double m = 0.5 * (a + b);
    (g(m) >= 0.0 ? a : b) = m;
  }
  return b;
}

// A joint limit inside the swing: q3 (swing hip) may not pass 0.3 rad, which
// the gait crosses at ~0.24 s at ~3.5 rad/s. The run ends there with the
// joint-limit status, the last grid sample before it kept, and the event time
// equal (to 1e-12 s) to a bisection on the dense output of the same tight
// solution stepped without root functions (measured 3e-16 s), and to 1e-12 s of a
// bisection on a fine RK4 (h = 10 us, partial steps from the grid time before it;
// measured 4e-14 s: the two solutions agree to ~1e-13 rad there).
TEST(Adaptive, JointLimitLocatedToAPicosecond) {
  const Rig rig;
  constexpr double kBound = 0.3;
  SimOptions opt = bdf(1e-12, 1e-14);
  opt.limits.upper[3] = kBound;
  const RunResult r = rig.run(opt);
  ASSERT_EQ(r.status, RunStatus::JointLimit) << r.reason;
  const double te = r.event_time_s;
  EXPECT_GT(te, r.end_time_s);
  EXPECT_LE(te, r.end_time_s + opt.dt_s);
  EXPECT_NE(r.reason.find(fmt::format("{:.12f}", te)), std::string::npos) << r.reason;
  EXPECT_EQ(r.trajectory.samples.back().t, r.end_time_s);

  // The same solution stepped one step at a time, the crossing bisected on its dense output.
  ClosedLoopStepper st({&rig.nominal, &rig.plant, &rig.gait, rig.controller.get()}, bdf(1e-12, 1e-14));
  std::string why;
  ASSERT_EQ(st.reset(initial_state_on_reference(rig.gait), why), RunStatus::Completed);
  LoopOde ode(st);
  const std::size_t n = 10 + static_cast<std::size_t>(rig.controller->state_size());
  AdaptiveOptions ao;
  ao.rtol = 1e-12;
  ao.atol = 1e-14;
  BdfIntegrator integ(n, ode, ao);
  std::vector<double> y(n);
  for (int i = 0; i < 5; ++i)
    y[static_cast<std::size_t>(i)] = st.q()[i], y[static_cast<std::size_t>(5 + i)] = st.dq()[i];
  std::copy(st.controller_state().begin(), st.controller_state().end(), y.begin() + 10);
  integ.start(0.0, y, 0.6);
  double t = 0.0, tb = -1.0;
  // Its first call as simulate()'s (CVODE's first step is estimated from the first output time), then one step at a time.
  ASSERT_EQ(integ.advance(1e-3, y, t), BdfIntegrator::Result::Reached);
  t = integ.time();
  while (t < 0.6 && tb < 0.0) {
    ASSERT_EQ(integ.step(y, t), BdfIntegrator::Result::Reached);
    if (y[3] > kBound) {
      std::vector<double> w(n);
      tb = bisect(integ.step_start(), t, [&](double tm) {
        integ.dense(tm, w);
        return kBound - w[3];
      });
    }
  }
  report("|t_event - t_bisection| (same solution), s", std::abs(te - tb));
  EXPECT_LE(std::abs(te - tb), 1e-12) << fmt::format("root {:.15f}, bisection {:.15f}", te, tb);

  // A fine RK4's crossing, bisected on its own partial steps from the grid time before it.
  SimOptions fine;
  fine.dt_s = 1e-5;
  ClosedLoopStepper rk(ClosedLoopSetup{&rig.nominal, &rig.plant, &rig.gait, rig.controller.get()}, fine);
  ASSERT_EQ(rk.reset(initial_state_on_reference(rig.gait), why), RunStatus::Completed);
  while (rk.q()[3] <= kBound) {
    rk.evaluate();
    rk.integrate(fine.dt_s);
    if (rk.trial_q()[3] > kBound) break;
    ASSERT_EQ(rk.accept(why), RunStatus::Completed);
  }
  const double t0 = rk.time();
  const double tr = bisect(t0, t0 + fine.dt_s, [&](double tm) {
    rk.integrate(tm - t0);
    return kBound - rk.trial_q()[3];
  });
  report("|t_event - t_rk4 10us|, s", std::abs(te - tr));
  EXPECT_LE(std::abs(te - tr), 1e-12);
}

// A controller that turns non-finite at t* (its torque NaN from then on).
class NanAfter final : public Controller {
 public:
  NanAfter(std::unique_ptr<Controller> c, double t) : c_(std::move(c)), t_(t) {}
  std::string name() const override { return "nan_after"; }
  int state_size() const override { return c_->state_size(); }
  void initial_state(std::span<double> x) const override { c_->initial_state(x); }
  void compute(const ControlContext& ctx, std::span<const double> x, ControlOutput& out,
               std::span<double> dx) const override {
    c_->compute(ctx, x, out, dx);
    if (ctx.t >= t_) out.tau_q[2] = std::numeric_limits<double>::quiet_NaN();
  }
  std::unique_ptr<Controller> clone() const override { return std::make_unique<NanAfter>(c_->clone(), t_); }

 private:
  std::unique_ptr<Controller> c_;
  double t_;
};

// The run ends NonFinite with the time the closed loop stops being finite,
// located to 1e-12 s (the step shrinks to 2.5e-13 s before CVODE gives up).
TEST(Adaptive, NonFiniteClosedLoopLocated) {
  Rig rig;
  constexpr double kT = 0.2345678901234;
  const NanAfter c(std::move(rig.controller), kT);
  const RunResult r =
      simulate({&rig.nominal, &rig.plant, &rig.gait, &c}, initial_state_on_reference(rig.gait), bdf(1e-10, 1e-12));
  ASSERT_EQ(r.status, RunStatus::NonFinite) << r.reason;
  report("t* - t_event, s", kT - r.event_time_s);
  EXPECT_LE(r.event_time_s, kT);
  EXPECT_GE(r.event_time_s, kT - 1e-12);
  EXPECT_DOUBLE_EQ(r.end_time_s, 0.234);  // the last grid sample before it
  EXPECT_NE(r.reason.find("non-finite"), std::string::npos) << r.reason;
}

// A controller's exception inside CVODE's right-hand side reaches simulate()'s
// caller unchanged (a Python controller's KeyboardInterrupt), not through C frames.
class ThrowsAfter final : public Controller {
 public:
  explicit ThrowsAfter(double t) : t_(t) {}
  std::string name() const override { return "throws_after"; }
  int state_size() const override { return 0; }
  void initial_state(std::span<double>) const override {}
  void compute(const ControlContext& ctx, std::span<const double>, ControlOutput& out,
               std::span<double>) const override {
    if (ctx.t > t_) throw std::domain_error("controller gave up");
    out.tau_q = Vec5::Zero();
  }
  std::unique_ptr<Controller> clone() const override { return std::make_unique<ThrowsAfter>(t_); }

 private:
  double t_;
};

TEST(Adaptive, AControllersExceptionPropagates) {
  const Rig rig;
  const ThrowsAfter c(0.01);
  EXPECT_THROW(
      simulate({&rig.nominal, &rig.plant, &rig.gait, &c}, initial_state_on_reference(rig.gait), bdf(1e-10, 1e-12)),
      std::domain_error);
}

// Sampled mode: the plant under the held torque from sample to sample, the
// adaptation one Euler step per sample. Against RK4 with 100 substeps (h = 10 us,
// the same semantics; Phi = 0.2: the stable 1 kHz loop, RESULTS.md §5). Measured
// 2.0e-9 rad (SMC), 1.0e-8 (CTC): CVODE restarts at every sample, at order 1, and
// its local errors (rtol 1e-10) add up over the 600 samples.
TEST(Adaptive, SampledModeMatchesFineRk4Substeps) {
  for (const char* kind : {"smc", "hybrid_smc", "ctc"}) {
    SCOPED_TRACE(kind);
    const Rig rig(0.2, kind);
    SimOptions rk = rig.sc.sim;
    rk.mode = SimMode::Sampled;
    rk.substeps = 100;
    SimOptions ad = bdf(1e-10, 1e-12);
    ad.mode = SimMode::Sampled;
    const RunResult a = rig.run(ad), b = rig.run(rk);
    ASSERT_TRUE(a.ok()) << a.reason;
    ASSERT_TRUE(b.ok()) << b.reason;
    const double d = max_deviation(a, b);
    report(std::string(kind) + " sampled: max |q - q_rk4/100|", d);
    EXPECT_LT(d, 5e-8);
    report(std::string(kind) + " sampled: integrator steps per sample", double(a.integrator_stats.steps) / 600.0);
    for (int l = 0; l < 4; ++l) EXPECT_NEAR(a.metrics.chattering[l], b.metrics.chattering[l], 1e-6);
  }
}

// The walker's hook: an Event stops integrate() at its root (the hip passing
// x = 0 at mid-step here), trial_at_event() says so and accept() moves there,
// off the grid; the next integrate(dt) goes on from it.
TEST(Adaptive, EventStopsTheStepAtItsRoot) {
  const Rig rig;
  ClosedLoopStepper st({&rig.nominal, &rig.plant, &rig.gait, rig.controller.get()}, bdf(1e-12, 1e-14));
  const Vec5 hip = rig.plant.model_at_zero().point_coefficients(Point::Hip);
  struct HipPastFoot final : ClosedLoopStepper::Event {
    explicit HipPastFoot(const Vec5& c) : coef(c) {}
    double value(double, const Vec5& q, const Vec5&) const override {
      return -Model::position_from(coef, Trig::of(to_absolute(q)))[0];  // falls through 0 as the hip passes the foot
    }
    Vec5 coef;
  } event(hip);
  st.set_event(&event);
  std::string why;
  ASSERT_EQ(st.reset(initial_state_on_reference(rig.gait), why), RunStatus::Completed);
  ASSERT_GT(event.value(0.0, st.q(), st.dq()), 0.0);
  int grid_steps = 0;
  for (;;) {
    st.evaluate();
    st.integrate(1e-3);
    if (st.trial_at_event()) break;
    ASSERT_EQ(st.accept(why), RunStatus::Completed) << why;
    ASSERT_LT(++grid_steps, 600);
  }
  const double te = st.trial_time();
  EXPECT_GT(te, grid_steps * 1e-3);
  EXPECT_LT(te, (grid_steps + 1) * 1e-3);
  report("hip x at the event (m)", -event.value(te, st.trial_q(), st.trial_dq()));
  EXPECT_LT(std::abs(event.value(te, st.trial_q(), st.trial_dq())), 1e-12);
  ASSERT_EQ(st.accept(why), RunStatus::Completed) << why;
  EXPECT_EQ(st.step_time(), te);
  st.set_event(nullptr);
  st.evaluate();
  st.integrate(1e-3);
  EXPECT_FALSE(st.trial_at_event());
  ASSERT_EQ(st.accept(why), RunStatus::Completed) << why;
  EXPECT_NEAR(st.step_time(), te + 1e-3, 1e-15);
}

TEST(Adaptive, StepBoundEndsTheRun) {
  const Rig rig(1e-4);
  SimOptions o = bdf(1e-10, 1e-12);
  o.max_steps = 50;
  const RunResult r = rig.run(o);
  EXPECT_EQ(r.status, RunStatus::StepLimit);
  EXPECT_NE(r.reason.find("more than sim.max_steps = 50 integrator steps"), std::string::npos) << r.reason;
  EXPECT_EQ(r.integrator_stats.steps, 50u);
  EXPECT_LT(r.end_time_s, 0.6);
}

// RK4 stays the default and ignores the adaptive keys: the same bits whatever they say.
TEST(Adaptive, Rk4IsTheDefaultAndIgnoresTheAdaptiveKeys) {
  EXPECT_EQ(SimOptions{}.integrator, Integrator::Rk4);
  const Rig rig;
  SimOptions odd;
  odd.rtol = 1e-3;
  odd.atol = 0.5;
  odd.max_steps = 3;
  const RunResult a = rig.run(SimOptions{}), b = rig.run(odd);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t k = 0; k < a.trajectory.size(); ++k) {
    ASSERT_EQ(a.trajectory.samples[k].q, b.trajectory.samples[k].q);
    ASSERT_EQ(a.trajectory.samples[k].tau_q, b.trajectory.samples[k].tau_q);
  }
  EXPECT_EQ(a.integrator_stats.steps, 0u);
  // Table 2's SMC row (README, docs/RESULTS.md §1).
  EXPECT_EQ(fmt::format("{:.3e} {:.3e} {:.3e} {:.3e}", a.metrics.max_abs_error[0], a.metrics.max_abs_error[1],
                        a.metrics.max_abs_error[2], a.metrics.max_abs_error[3]),
            "7.491e-05 4.574e-05 3.944e-05 5.785e-05");
  // An RK4 scenario's resolved dump has no adaptive keys; an adaptive one has them.
  Scenario sc = Scenario::paper();
  const std::string rk4 = io::scenario_to_yaml_text(sc);
  EXPECT_EQ(rk4.find("rtol"), std::string::npos);
  sc.sim.integrator = Integrator::CvodeBdf;
  const std::string ad = io::scenario_to_yaml_text(sc);
  EXPECT_NE(ad.find("rtol: 1e-10"), std::string::npos) << ad;
  EXPECT_NE(ad.find("max_steps: 1000000"), std::string::npos) << ad;
  EXPECT_EQ(io::scenario_from_yaml(YAML::Load(ad), "x").sim.integrator, Integrator::CvodeBdf);
}

TEST(Adaptive, BadValuesAreNamed) {
  auto error_of = [](const std::string& yaml) {
    try {
      io::scenario_from_yaml(YAML::Load(yaml), "x");
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of("{sim: {integrator: cvode_bdf, rtol: 1e-20}}").find("sim.rtol"), std::string::npos);
  EXPECT_NE(error_of("{sim: {integrator: cvode_bdf, rtol: 0.5}}").find("sim.rtol"), std::string::npos);
  EXPECT_NE(error_of("{sim: {integrator: cvode_bdf, atol: 0}}").find("sim.atol"), std::string::npos);
  EXPECT_NE(error_of("{sim: {integrator: cvode_bdf, atol: -1}}").find("sim.atol"), std::string::npos);
  EXPECT_NE(error_of("{sim: {integrator: cvode_bdf, max_steps: 0}}").find("sim.max_steps"), std::string::npos);
  EXPECT_NE(error_of("{sim: {integrator: cvode_bdf, max_steps: 100000000}}").find("sim.max_steps"), std::string::npos);
  const std::string sub = error_of("{sim: {integrator: cvode_bdf, mode: sampled, substeps: 4}}");
  EXPECT_NE(sub.find("sim.substeps: must be 1 with integrator cvode_bdf (it chooses its own steps), got 4"),
            std::string::npos)
      << sub;
  EXPECT_NE(error_of("{sim: {integrator: dopri5}}").find("sim.integrator: must be 'rk4' or 'cvode_bdf', got 'dopri5'"),
            std::string::npos);
  EXPECT_EQ(error_of("{sim: {integrator: cvode_bdf, rtol: 1e-8, atol: 1e-10, max_steps: 1000}}"), "");
}

// The four-robots-per-step lanes take RK4's fixed steps only: a campaign with the
// adaptive integrator runs one robot at a time.
TEST(Adaptive, TheLanesRefuseIt) {
  const Rig rig;
  EXPECT_TRUE(batch_supports(*rig.controller, SimOptions{}));
  EXPECT_FALSE(batch_supports(*rig.controller, bdf(1e-10, 1e-12)));
}

}  // namespace
}  // namespace biped
