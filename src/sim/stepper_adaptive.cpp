// The stepper's adaptive path (sim/stepper.hpp, SimOptions::integrator =
// CvodeBdf): the closed loop, or in sampled mode the plant under the held
// torque, as CVODE's ODE; the limit checks as its root functions; the trial
// state of integrate() read from its dense output at the step's end.
#include <cmath>
#include <fmt/format.h>
#include <vector>

#include "biped/sim/stepper.hpp"

namespace biped {

// y = [q (5), dq (5), x (nx, continuous mode only)]; time is the reference's.
// Events: q_i - lower_i and upper_i - q_i for every finite limit, the hip's
// height above min_hip_height_m, then the stepper's Event (+1 while none is set).
struct ClosedLoopStepper::AdaptiveLoop final : OdeSystem {
  AdaptiveLoop(ClosedLoopStepper& s, std::size_t n) : st(s), nx(s.opt_.mode == SimMode::Continuous ? s.nx_ : 0) {
    const JointLimits& lim = s.opt_.limits;
    for (int i = 0; i < 5; ++i) {
      if (std::isfinite(lim.lower[i])) limits.push_back({i, lim.lower[i], 1.0});
      if (std::isfinite(lim.upper[i])) limits.push_back({i, lim.upper[i], -1.0});
    }
    y.assign(n, 0.0);
    AdaptiveOptions o;
    o.rtol = s.opt_.rtol;
    o.atol = s.opt_.atol;
    o.max_steps = s.opt_.max_steps;
    bdf = std::make_unique<BdfIntegrator>(n, *this, o);
  }

  static void unpack(std::span<const double> v, Vec5& q, Vec5& dq) {
    for (int i = 0; i < 5; ++i) q[i] = v[static_cast<std::size_t>(i)], dq[i] = v[static_cast<std::size_t>(5 + i)];
  }

  bool rhs(double t, std::span<const double> v, std::span<double> dv) override {
    Vec5 q, dq;
    unpack(v, q, dq);
    if (!(q.allFinite() && dq.allFinite())) return false;
    const Vec5 a = st.opt_.mode == SimMode::Continuous ? st.derivative(t, q, dq, v.subspan(10, nx), dv.subspan(10, nx))
                                                       : st.held_derivative(t, q, dq);
    bool finite = a.allFinite();
    for (int i = 0; i < 5; ++i) dv[static_cast<std::size_t>(i)] = dq[i], dv[static_cast<std::size_t>(5 + i)] = a[i];
    for (std::size_t i = 10; i < dv.size(); ++i) finite = finite && std::isfinite(dv[i]);
    return finite;
  }

  int events() const override { return static_cast<int>(limits.size()) + 2; }

  void event_values(double t, std::span<const double> v, std::span<double> g) override {
    Vec5 q, dq;
    unpack(v, q, dq);
    std::size_t k = 0;
    for (const Limit& l : limits) g[k++] = l.sign * (q[l.joint] - l.bound);
    const Trig trig = Trig::of(to_absolute(q));
    g[k++] = Model::position_from(st.hip_coef_, trig)[1] - st.opt_.min_hip_height_m;
    g[k] = st.event_ ? st.event_->value(t, q, dq) : 1.0;
  }
  int user_event() const { return static_cast<int>(limits.size()) + 1; }

  struct Limit {
    int joint;
    double bound, sign;  // g = sign (q_joint - bound) > 0 inside the range
  };
  ClosedLoopStepper& st;
  std::size_t nx;
  std::vector<Limit> limits;
  std::vector<double> y;  // the integrator's start and result
  std::unique_ptr<BdfIntegrator> bdf;
};

ClosedLoopStepper::~ClosedLoopStepper() = default;

void ClosedLoopStepper::AdaptiveLoopDelete::operator()(AdaptiveLoop* a) const { delete a; }

void ClosedLoopStepper::make_adaptive() {
  const std::size_t n = 10 + (opt_.mode == SimMode::Continuous ? static_cast<std::size_t>(nx_) : 0);
  adaptive_.reset(new AdaptiveLoop(*this, n));
}

const BdfIntegrator* ClosedLoopStepper::adaptive_integrator() const {
  return adaptive_ ? adaptive_->bdf.get() : nullptr;
}

void ClosedLoopStepper::adaptive_step(double h) {
  AdaptiveLoop& a = *adaptive_;
  BdfIntegrator& bdf = *a.bdf;
  std::vector<double>& y = a.y;
  const double target = t_try_;
  const bool sampled = opt_.mode == SimMode::Sampled;
  auto start_here = [&](double stop, double first_step) {
    for (int i = 0; i < 5; ++i) y[static_cast<std::size_t>(i)] = q_[i], y[static_cast<std::size_t>(5 + i)] = dq_[i];
    for (std::size_t i = 0; i < a.nx; ++i) y[10 + i] = x_[i];
    bdf.start(t_ref_, y, stop, first_step);
  };
  if (sampled) {
    // The held torque starts here: a new solution per sample, its first step CVODE's estimate (measured on
    // sampled.yaml: 58 % of the evaluations and a quarter of the Jacobians of starting from the step the last
    // sample would have taken next, which the restart at order 1 often rejects).
    start_here(target, 0.0);
  } else if (!adaptive_started_ || target < bdf.step_start()) {
    // From the current state (after reset() / restart(), or asked for a time its last step no longer covers),
    // never past the run's end (the reference's last time).
    const double end = static_cast<double>(n_steps_) * opt_.dt_s;
    start_here(end > target ? end : target, 0.0);
    adaptive_started_ = true;
  }
  double t = target;
  BdfIntegrator::Result r = BdfIntegrator::Result::Failed;
  try {
    r = bdf.advance(target, y, t);
  } catch (...) {  // the controller threw inside a right-hand side: the next integrate() starts afresh
    adaptive_started_ = false;
    throw;
  }
  AdaptiveLoop::unpack(y, q_try_, dq_try_);
  if (sampled) {
    for (int i = 0; i < nx_; ++i) x_try_[i] = x_[i] + h * k1_[i];  // adaptation: forward Euler per sample
  } else {
    for (std::size_t i = 0; i < a.nx; ++i) x_try_[i] = y[10 + i];
  }
  adaptive_outcome(r, t);
}

// What the integrator's result means for accept(): a full or partial step, a
// stop at the Event, or a failure with the check's status and a reason naming
// the located time (12 decimals: the root finding's 1e-12 s).
void ClosedLoopStepper::adaptive_outcome(BdfIntegrator::Result r, double t) {
  using R = BdfIntegrator::Result;
  try_status_ = RunStatus::Completed;
  trial_at_event_ = false;
  event_t_ = std::numeric_limits<double>::quiet_NaN();
  const double tp = t0_ + t;  // plant time
  switch (r) {
    case R::Reached: return;
    case R::Root: {
      const int e = adaptive_->bdf->root_event();
      if (e == adaptive_->user_event()) {
        t_try_ = t;
        try_full_ = false;
        trial_at_event_ = true;
        return;
      }
      event_t_ = tp;
      Trig trig;
      try_status_ = check_state(opt_, hip_coef_, tp, q_try_, dq_try_, x_try_, trig, try_why_, 12);
      if (try_status_ == RunStatus::Completed) {  // the root's value is exactly 0: the bound reached, not passed
        const bool hip = e == static_cast<int>(adaptive_->limits.size());
        try_status_ = hip ? RunStatus::HipOnGround : RunStatus::JointLimit;
        try_why_ = hip ? fmt::format("hip height reached the limit {} m at t = {:.12f} s", opt_.min_hip_height_m, tp)
                       : fmt::format("joint q{} reached its bound {} at t = {:.12f} s",
                                     adaptive_->limits[static_cast<std::size_t>(e)].joint,
                                     adaptive_->limits[static_cast<std::size_t>(e)].bound, tp);
      }
      return;
    }
    case R::NonFinite:
      event_t_ = tp;
      try_status_ = RunStatus::NonFinite;
      try_why_ = fmt::format("non-finite closed loop past t = {:.12f} s (no finite step beyond it)", tp);
      return;
    case R::StepLimit:
      try_status_ = RunStatus::StepLimit;
      try_why_ = fmt::format("more than sim.max_steps = {} integrator steps by t = {:.6f} s", opt_.max_steps, tp);
      return;
    case R::Failed:
      try_status_ = RunStatus::IntegratorFailed;
      try_why_ = fmt::format("cvode_bdf failed at t = {:.12f} s: {}", tp, adaptive_->bdf->message());
      return;
  }
}

}  // namespace biped
