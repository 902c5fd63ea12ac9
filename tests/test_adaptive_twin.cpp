// sim.integrator: cvode_bdf against a plain twin written here: classical RK4
// with step doubling (the error of a step h estimated by two steps h/2, local
// extrapolation, steps cut to end on the output grid) on the closed loop
// evaluated plainly, as tests/test_plain_twin.cpp does: the true robot's
// acceleration in q from TruePlant::relative_dynamics solved with Eigen's LLT,
// ClockGait::at, the nominal relative_dynamics and the controller objects. None
// of the stepper, none of SUNDIALS. Both modes: continuous (the controller in
// every evaluation) and sampled (torque held from sample to sample, the
// adaptation by one forward-Euler step per sample).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <vector>

#include "biped/model/relative.hpp"
#include "biped/sim/scenario.hpp"
#include "support.hpp"

namespace biped {
namespace {

using test_support::report;

struct State {
  Vec5 q, dq;
  std::vector<double> x;
};

class PlainAdaptiveTwin {
 public:
  PlainAdaptiveTwin(const Scenario& sc, const Controller& c, double tol)
      : nominal_(sc.model), plant_(sc.model, sc.uncertainty), gait_(sc.gait, sc.model), c_(c), tol_(tol) {}

  // The torque of the controller at (t, s), its dx into dx.
  Vec5 control(double t, const State& s, std::vector<double>& dx) const {
    const GaitSample ref = gait_.at(t);
    const RelativeDynamics nom = relative_dynamics(nominal_, s.q, s.dq);
    const ControlContext ctx{t, &s.q, &s.dq, &ref, &nom};
    ControlOutput out;
    dx.assign(s.x.size(), 0.0);
    c_.compute(ctx, s.x, out, dx);
    return out.tau_q;
  }
  Vec5 acceleration(double t, const State& s, const Vec5& tau) const {
    RelativeDynamics r;
    plant_.relative_dynamics(Trig::of(to_absolute(s.q)), s.dq, t, r);
    return r.H.llt().solve(tau - plant_.disturbance(t) - r.B - r.G);
  }
  // The state's derivative: the controller inside (continuous), or the torque held and x frozen (sampled).
  State derivative(double t, const State& s, const Vec5* held) const {
    State d{s.dq, Vec5::Zero(), std::vector<double>(s.x.size(), 0.0)};
    d.dq = acceleration(t, s, held ? *held : control(t, s, d.x));
    return d;
  }
  static State axpy(const State& s, double a, const State& k) {
    State o{s.q + a * k.q, s.dq + a * k.dq, s.x};
    for (std::size_t i = 0; i < o.x.size(); ++i) o.x[i] += a * k.x[i];
    return o;
  }
  State rk4(double t, const State& s, double h, const Vec5* held) const {
    const State k1 = derivative(t, s, held), k2 = derivative(t + h / 2, axpy(s, h / 2, k1), held);
    const State k3 = derivative(t + h / 2, axpy(s, h / 2, k2), held), k4 = derivative(t + h, axpy(s, h, k3), held);
    State o = axpy(s, h / 6, k1);
    o = axpy(o, h / 3, k2);
    o = axpy(o, h / 3, k3);
    return axpy(o, h / 6, k4);
  }
  // From t to t_end by step doubling; h is the step to try first, and is left at the next one's.
  State integrate(double t, double t_end, State s, double& h, const Vec5* held) const {
    while (t < t_end) {
      const double hs = std::min(h, t_end - t);
      const State one = rk4(t, s, hs, held), half = rk4(t + hs / 2, rk4(t, s, hs / 2, held), hs / 2, held);
      double err = 0.0;  // max over components of |half - one| / 15 against atol + rtol |y|, rtol = atol = tol
      auto scale = [&](double a, double b) { return std::abs(a - b) / 15.0 / (tol_ + tol_ * std::abs(b)); };
      for (int i = 0; i < 5; ++i) err = std::max({err, scale(one.q[i], half.q[i]), scale(one.dq[i], half.dq[i])});
      for (std::size_t i = 0; i < s.x.size(); ++i) err = std::max(err, scale(one.x[i], half.x[i]));
      if (err <= 1.0) {
        s = axpy(half, 1.0 / 15.0, axpy(half, -1.0, one));  // Richardson: half + (half - one) / 15
        t = hs == t_end - t ? t_end : t + hs;
      }
      const double grow = err > 0.0 ? 0.9 * std::pow(err, -0.2) : 4.0;
      if (hs == h || err > 1.0) h = hs * std::clamp(grow, 0.2, 4.0);
    }
    return s;
  }

  // The grid states q(t_k), t_k = k dt, of a run in opt's mode.
  std::vector<Vec5> run(const SimOptions& opt) const {
    const GaitSample g0 = gait_.at(0.0);
    State s{g0.q, g0.dq, std::vector<double>(static_cast<std::size_t>(c_.state_size()), 0.0)};
    c_.initial_state(s.x);
    const auto n = static_cast<std::size_t>(std::llround(opt.duration_s / opt.dt_s));
    std::vector<Vec5> q{s.q};
    double h = 1e-5;
    for (std::size_t k = 0; k < n; ++k) {
      const double t = static_cast<double>(k) * opt.dt_s, t1 = static_cast<double>(k + 1) * opt.dt_s;
      if (opt.mode == SimMode::Continuous) {
        s = integrate(t, t1, s, h, nullptr);
      } else {
        std::vector<double> dx;
        const Vec5 tau = control(t, s, dx);
        State next = integrate(t, t1, State{s.q, s.dq, {}}, h, &tau);
        next.x = s.x;
        for (std::size_t i = 0; i < next.x.size(); ++i) next.x[i] += opt.dt_s * dx[i];
        s = next;
      }
      q.push_back(s.q);
    }
    return q;
  }

 private:
  Model nominal_;
  TruePlant plant_;
  ClockGait gait_;
  const Controller& c_;
  double tol_;
};

// max over the grid and joints of |q - q_twin|.
double deviation(const RunResult& r, const std::vector<Vec5>& twin) {
  EXPECT_EQ(r.trajectory.size(), twin.size());
  double d = 0.0;
  for (std::size_t k = 0; k < std::min(twin.size(), r.trajectory.size()); ++k)
    d = std::max(d, (r.trajectory.samples[k].q - twin[k]).cwiseAbs().maxCoeff());
  return d;
}

void compare(const Scenario& sc, double twin_tol, double tolerance, const std::string& label) {
  const Model nominal(sc.model);
  const TruePlant plant(sc.model, sc.uncertainty);
  const ClockGait gait(sc.gait, sc.model);
  for (const ControllerSpec& spec : sc.controllers) {
    SCOPED_TRACE(label + " " + spec.name);
    const auto c = spec.build();
    const RunResult r = simulate({&nominal, &plant, &gait, c.get()}, initial_state_on_reference(gait), sc.sim);
    ASSERT_TRUE(r.ok()) << r.reason;
    const double d = deviation(r, PlainAdaptiveTwin(sc, *c, twin_tol).run(sc.sim));
    report(label + " " + spec.name + ": max |q - q_twin| (rad)", d);
    EXPECT_LT(d, tolerance);
  }
}

Scenario adaptive(SimMode mode, double duration_s) {
  Scenario sc = Scenario::paper();
  sc.sim.integrator = Integrator::CvodeBdf;
  sc.sim.mode = mode;
  sc.sim.duration_s = duration_s;
  return sc;
}

// The paper's experiment (CTC, SMC, hybrid SMC), continuous, rtol 1e-10 against a
// twin at 1e-11. Measured: 5.3e-10 rad at most (the ankle q0, unactuated).
TEST(AdaptiveTwin, ContinuousOnThePapersExperiment) {
  compare(adaptive(SimMode::Continuous, 0.6), 1e-11, 5e-9, "continuous");
}

// The stiff thin layer (classical SMC, Phi = 1e-4: the layer's gain 2e6 1/s),
// the first 10 ms (the twin's explicit steps are bounded near 1.4 us there). Measured 1.0e-11 rad.
TEST(AdaptiveTwin, ContinuousOnTheThinLayer) {
  Scenario sc = adaptive(SimMode::Continuous, 0.01);
  SmcParams p = SmcParams::classical();
  p.phi = 1e-4;
  sc.controllers = {ControllerSpec::make("smc", "smc", p)};
  compare(sc, 1e-12, 1e-10, "thin layer");
}

// Sampled mode at Phi = 0.2 (the 1 kHz loop that is stable, docs/RESULTS.md §5).
// Measured 2.0e-9 rad (SMC), 1.0e-8 (CTC; RK4 at 100 substeps is as far, to 5 digits:
// tests/test_adaptive.cpp): CVODE restarts at order 1 at every sample and its local errors add up.
TEST(AdaptiveTwin, SampledOnThePapersPlant) {
  Scenario sc = adaptive(SimMode::Sampled, 0.6);
  for (ControllerSpec& c : sc.controllers)
    if (auto* smc = std::any_cast<SmcParams>(&c.params)) smc->phi = 0.2;
  compare(sc, 1e-12, 5e-8, "sampled");
}

}  // namespace
}  // namespace biped
