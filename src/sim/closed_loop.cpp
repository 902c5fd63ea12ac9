#include "biped/sim/closed_loop.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <fmt/format.h>
#include <limits>
#include <stdexcept>

#include "biped/numerics/spd_solve.hpp"
#include "biped/sim/contact.hpp"
#include "biped/sim/stepper.hpp"
#include "stepper_detail.hpp"

namespace biped {

using stepper_detail::absolute_of;

const char* to_string(SimMode m) { return m == SimMode::Continuous ? "continuous" : "sampled"; }
bool sim_mode_from_string(const std::string& s, SimMode& out) {
  if (s == "continuous")
    out = SimMode::Continuous;
  else if (s == "sampled")
    out = SimMode::Sampled;
  else
    return false;
  return true;
}

const char* to_string(RunStatus s) {
  switch (s) {
    case RunStatus::Completed: return "completed";
    case RunStatus::NonFinite: return "non_finite";
    case RunStatus::JointLimit: return "joint_limit";
    case RunStatus::HipOnGround: return "hip_on_ground";
    case RunStatus::ContactLost: return "contact_lost";
    case RunStatus::StepLimit: return "step_limit";
    case RunStatus::IntegratorFailed: return "integrator_failed";
  }
  return "?";
}

std::vector<std::string> SimOptions::problems(const std::string& prefix) const {
  std::vector<std::string> out;
  if (!std::isfinite(dt_s) || !(dt_s > 0.0)) out.push_back(fmt::format("{}dt_s: must be > 0, got {}", prefix, dt_s));
  if (!std::isfinite(duration_s) || !(duration_s > 0.0))
    out.push_back(fmt::format("{}duration_s: must be > 0, got {}", prefix, duration_s));
  else if (std::isfinite(dt_s) && dt_s > duration_s)
    out.push_back(fmt::format("{}dt_s: must not exceed duration_s = {}, got {}", prefix, duration_s, dt_s));
  if (substeps < 1) out.push_back(fmt::format("{}substeps: must be >= 1, got {}", prefix, substeps));
  if (integrator != Integrator::Rk4) {
    if (substeps != 1)
      out.push_back(fmt::format("{}substeps: must be 1 with integrator {} (it chooses its own steps), got {}", prefix,
                                to_string(integrator), substeps));
    if (!(rtol >= kMinRtol && rtol <= kMaxRtol))
      out.push_back(fmt::format("{}rtol: must lie in [{:g}, {:g}], got {}", prefix, kMinRtol, kMaxRtol, rtol));
    if (!(atol > 0.0 && atol <= kMaxAtol))
      out.push_back(fmt::format("{}atol: must lie in (0, {:g}], got {}", prefix, kMaxAtol, atol));
    if (max_steps < 1) out.push_back(fmt::format("{}max_steps: must be >= 1, got {}", prefix, max_steps));
  }
  if (record_every < 1) out.push_back(fmt::format("{}record_every: must be >= 1, got {}", prefix, record_every));
  for (int l = 0; l < 4; ++l)
    if (!(torque_limit[l] > 0.0))
      out.push_back(
          fmt::format("{}torque_limit[{}]: must be > 0 (use .inf for none), got {}", prefix, l, torque_limit[l]));
  if (!std::isfinite(contact.mu) || !(contact.mu > 0.0))
    out.push_back(fmt::format("{}contact.mu: must be > 0, got {}", prefix, contact.mu));
  const auto sp = sensing_problems(sensing, actuation, dt_s, mode == SimMode::Sampled, integrator == Integrator::Rk4);
  out.insert(out.end(), sp.begin(), sp.end());
  // The pushes' keys are the scenario's environment section's, not under the prefix.
  const auto ep = environment_problems(EnvironmentOptions{pushes}, true);
  out.insert(out.end(), ep.begin(), ep.end());
  if (!pushes.empty() && integrator != Integrator::Rk4)
    out.push_back(
        fmt::format("{}integrator: environment.pushes needs rk4 (the push is held over each fixed step), got {}",
                    prefix, to_string(integrator)));
  for (int i = 0; i < 5; ++i)
    if (!(limits.lower[i] < limits.upper[i]))
      out.push_back(
          fmt::format("{}limits[{}]: need lower < upper, got [{}, {}]", prefix, i, limits.lower[i], limits.upper[i]));
  return out;
}

InitialState initial_state_on_reference(const ClockGait& ref) {
  const GaitSample g = ref.at(0.0);
  return {g.q, g.dq};
}

namespace {

// The true acceleration in q from H theta_dd + B + G = T^T (tau_q - d), q_dd = T theta_dd:
// the same solution as H_q q_dd + B_q + G_q = tau_q - d (H_q = S^T H S), without forming H_q.
inline Vec5 true_acceleration(const SpdFactor& H, const Dynamics& d, const Vec5& tau_q, const Vec5& disturbance) {
  return to_relative(H.solve(torque_to_absolute(tau_q - disturbance) - d.B - d.G));
}

// No NaN or infinity in x: a double is not finite exactly when its exponent
// bits are all ones (those live in the upper 32 bits). Without branches, so
// the compiler vectorises the loop (the adaptive state is checked every step).
inline bool all_finite(std::span<const double> x) {
  constexpr std::uint32_t kExponent = 0x7ff00000u;
  std::uint32_t bad = 0;
  for (const double v : x) {
    const auto hi = static_cast<std::uint32_t>(std::bit_cast<std::uint64_t>(v) >> 32);
    bad |= static_cast<std::uint32_t>((hi & kExponent) == kExponent);
  }
  return bad == 0;
}

}  // namespace

ClosedLoopStepper::ClosedLoopStepper(const ClosedLoopSetup& setup, const SimOptions& opt) : s_(setup), opt_(opt) {
  if (!s_.nominal || !s_.plant || !(s_.reference || s_.reference_source) || !s_.controller)
    throw std::invalid_argument("simulate: incomplete setup");
  const auto pr = opt_.problems("sim.");
  if (!pr.empty()) throw std::invalid_argument("invalid simulation options: " + pr.front());
  nx_ = s_.controller->state_size();
  n_steps_ = static_cast<std::size_t>(std::llround(opt_.duration_s / opt_.dt_s));
  const Model& true0 = s_.plant->model_at_zero();
  hip_coef_ = true0.point_coefficients(Point::Hip);
  foot_coef_ = true0.point_coefficients(Point::SwingFoot);
  const auto n = static_cast<std::size_t>(nx_);
  x_.assign(n, 0.0);
  x_try_.assign(n, 0.0);
  k1_.assign(n, 0.0);
  work_.resize(n);
  for (int k = 0; k < 3; ++k) plant_cache_.t[k] = std::numeric_limits<double>::quiet_NaN();
  if (s_.reference_source) {
    source_ = s_.reference_source;
  } else {
    clock_source_.emplace(*s_.reference);
    source_ = &*clock_source_;
    // RK4's midpoints; the adaptive integrator asks the gait itself between the grid times.
    const bool midpoints = opt_.mode == SimMode::Continuous && opt_.integrator == Integrator::Rk4;
    if (s_.reference_table && s_.reference_table->serves(opt_.dt_s, n_steps_, midpoints)) {
      table_ = s_.reference_table;
    } else {
      own_table_ = std::make_unique<ReferenceTable>(*s_.reference, opt_.dt_s, n_steps_, midpoints);
      table_ = own_table_.get();
    }
    ev_.ref = &table_->start(0);
  }
  if (opt_.integrator != Integrator::Rk4) make_adaptive();
  if (opt_.sensing.active()) sensors_.emplace(opt_.sensing, opt_.dt_s, opt_.noise_seed);
  ActuationOptions motors = opt_.actuation;  // friction is the plant's (friction_); the rest the motors'
  motors.coulomb_Nm.setZero();
  motors.viscous_Nms.setZero();
  if (motors.active()) actuators_.emplace(motors, opt_.dt_s, opt_.noise_seed);
  friction_ = opt_.actuation.friction();
  if (!opt_.pushes.empty()) {
    pushes_ = PushSchedule(opt_.pushes);
    push_coef_ = true0.link_com_coefficients(2);  // the true torso's centre of mass
  }
}

const ClosedLoopStepper::PlantTerms& ClosedLoopStepper::plant_at(double t) {
  for (int k = 0; k < 3; ++k)
    if (plant_cache_.t[k] == t) return plant_cache_.v[k];
  const int k = plant_cache_.next;
  plant_cache_.next = (k + 1) % 3;
  plant_cache_.t[k] = t;
  plant_cache_.v[k].disturbance = s_.plant->disturbance(t);
  plant_cache_.v[k].inertial = s_.plant->inertial_at(t);
  return plant_cache_.v[k];
}

RunStatus ClosedLoopStepper::reset(const InitialState& x0, std::string& why) {
  if (s_.controller_initial_state.empty()) {
    s_.controller->initial_state(x_);
  } else {
    if (static_cast<int>(s_.controller_initial_state.size()) != nx_)
      throw std::invalid_argument(fmt::format("simulate: controller warm start has {} values, the controller needs {}",
                                              s_.controller_initial_state.size(), nx_));
    std::copy(s_.controller_initial_state.begin(), s_.controller_initial_state.end(), x_.begin());
  }
  return restart(x0, 0.0, why);
}

RunStatus ClosedLoopStepper::restart(const InitialState& x0, double plant_time, std::string& why) {
  n_ = 0;
  t_ref_ = 0.0;
  t0_ = plant_time;
  on_grid_ = true;
  adaptive_started_ = false;  // the adaptive integrator's solution starts again here
  q_ = x0.q;
  dq_ = x0.dq;
  if (sensors_) sensors_->reset(x0.q, x0.dq);
  if (actuators_) actuators_->reset();
  lagging_ = false;
  return check(plant_time, q_, dq_, x_, trig_, why);
}

void ClosedLoopStepper::dynamics(const PlantTerms& pt, const Trig& trig, const Vec5& dq, StepEvaluation& ev,
                                 bool with_nominal) {
  const Vec5 dth = absolute_of(dq);
  if (with_nominal) {
    Dynamics d;
    Model::dynamics_with(s_.nominal->inertial(), s_.nominal->params().gravity_mps2, d, pt.inertial, s_.plant->gravity(),
                         ev.truth, trig, dth);
    to_relative(d, ev.nominal);
  } else {
    Model::dynamics_with(pt.inertial, s_.plant->gravity(), trig, dth, ev.truth);
  }
}

void ClosedLoopStepper::evaluate_at(double t_ref, const GaitSample& ref, const Trig& trig, const Vec5& q,
                                    const Vec5& dq, std::span<const double> x, StepEvaluation& ev,
                                    std::span<double> dx) {
  const double t = t0_ + t_ref;
  ev.t = t;
  ev.ref = &ref;
  const PlantTerms& pt = plant_at(t);  // valid while no other time is looked up
  dynamics(pt, trig, dq, ev, true);
  const SpdFactor true_mass(ev.truth.H);  // independent of the controller: overlaps its compute
  const ControlContext ctx{t_ref, &q, &dq, &ref, &ev.nominal};
  s_.controller->compute(ctx, x, ev.control, dx);
  saturate(ev);
  ev.ddq = plant_acceleration(true_mass, ev.truth, trig, joint_torque(ev.control.tau_q, dq), pt.disturbance);
}

// The push enters as the generalised force J_T^T F of the torso COM in absolute angles (sim/environment.hpp).
Vec5 ClosedLoopStepper::plant_acceleration(const SpdFactor& H, const Dynamics& d, const Trig& trig, const Vec5& tau,
                                           const Vec5& disturbance) const {
  if (!pushing_) return true_acceleration(H, d, tau, disturbance);
  const Vec5 generalised = Model::jacobian_from(push_coef_, trig).transpose() * push_f_;
  return to_relative(H.solve(torque_to_absolute(tau - disturbance) + generalised - d.B - d.G));
}

void ClosedLoopStepper::saturate(StepEvaluation& ev) const {
  ev.saturated = 0;
  for (int l = 0; l < 4; ++l) {
    const double lim = opt_.torque_limit[l];
    double& u = ev.control.tau_q[l + 1];
    if (u > lim || u < -lim) {
      u = u > lim ? lim : -lim;
      ev.saturated |= 1u << l;
    }
  }
}

Vec5 ClosedLoopStepper::joint_torque(const Vec5& tau, const Vec5& dq) const {
  if (!friction_) return tau;
  return tau + friction_torque(opt_.actuation, dq);
}

Vec5 ClosedLoopStepper::held_acceleration(double t, const Trig& trig, const Vec5& dq, const Vec5& tau) {
  const PlantTerms& pt = plant_at(t);
  dynamics(pt, trig, dq, ev2_, false);  // the held torque needs no nominal model
  return plant_acceleration(SpdFactor(ev2_.truth.H), ev2_.truth, trig, joint_torque(tau, dq), pt.disturbance);
}

Vec5 ClosedLoopStepper::derivative(double t_ref, const Vec5& q, const Vec5& dq, std::span<const double> x,
                                   std::span<double> dx) {
  const Trig trig = Trig::of(absolute_of(q));
  evaluate_at(t_ref, source_at(t_ref, q, dq, ref2_), trig, q, dq, x, ev2_, dx);
  return ev2_.ddq;
}

Vec5 ClosedLoopStepper::held_derivative(double t_ref, const Vec5& q, const Vec5& dq) {
  return held_acceleration(t0_ + t_ref, Trig::of(absolute_of(q)), dq, ev_.control.tau_q);
}

void ClosedLoopStepper::hold_pushes(double h) {
  if (pushes_.empty()) return;  // held over the step from here (its midpoint's pulses)
  if (pushes_.has_impulses()) apply_impulse(pushes_.take_impulses(time(), h));
  push_f_ = pushes_.force_over(time(), h);
  pushing_ = push_f_[0] != 0.0 || push_f_[1] != 0.0;
}

void ClosedLoopStepper::evaluate() {
  ev_.trig = trig_;
  hold_pushes(opt_.dt_s);
  held_ = false;
  sample_start_ = time();
  const double t = t_ref_;
  if (sensors_ || actuators_) {
    evaluate_sensed(t);
  } else {
    const GaitSample& ref = table_ && on_grid_ ? table_->start(n_) : source_at(t, q_, dq_, ref1_);
    evaluate_at(t, ref, ev_.trig, q_, dq_, x_, ev_, k1_);
  }
  ev_.inertial = plant_at(t0_ + t).inertial;  // for ground_reaction()
}

// The closed loop as the integrator's right-hand side: each stage's sines and
// cosines when its position is known, the controller and the true plant at the
// stage (its reference from ref(k, t, q, dq)).
template <typename RefAt>
void ClosedLoopStepper::continuous_step(double h, double t_end, const RefAt& ref) {
  struct Rhs {
    Rhs(ClosedLoopStepper& s, const RefAt& r, double tm, double te) : st(s), ref(r), t_mid(tm), t_end(te) {}
    ClosedLoopStepper& st;
    const RefAt& ref;
    double t_mid, t_end;
    Trig trig[3];  // stages 2, 3, 4 (each set by position() before it is read)
    void position(int k, const Vec5& q) { trig[k - 2] = Trig::of(absolute_of(q)); }
    Vec5 stage(int k, const Vec5& q, const Vec5& v, std::span<const double> x, std::span<double> f) {
      const double t = k == 4 ? t_end : t_mid;
      st.evaluate_at(t, ref(k, t, q, v), trig[k - 2], q, v, x, st.ev2_, f);
      return st.ev2_.ddq;
    }
  } rhs(*this, ref, t_ref_ + 0.5 * h, t_end);
  rk4_step(rhs, h, q_, dq_, ev_.ddq, x_, k1_, work_, q_try_, dq_try_, x_try_);
}

void ClosedLoopStepper::integrate(double h) {
  try_full_ = h == opt_.dt_s;
  const bool grid = on_grid_ && try_full_;
  // On the grid the step ends exactly at the next step's time (the table's and the cache's).
  t_try_ = grid ? static_cast<double>(n_ + 1) * opt_.dt_s : t_ref_ + h;
  if (adaptive_) return adaptive_step(h);
  if (opt_.mode == SimMode::Sampled) return sampled_step(h);
  if (table_ && grid) {
    const ReferenceTable& table = *table_;
    const std::size_t n = n_;
    continuous_step(h, t_try_, [&table, n](int k, double, const Vec5&, const Vec5&) -> const GaitSample& {
      return k == 4 ? table.start(n + 1) : table.midpoint(n);
    });
  } else {
    continuous_step(h, t_try_, [this](int, double t, const Vec5& q, const Vec5& dq) -> const GaitSample& {
      return source_at(t, q, dq, ref2_);
    });
  }
}

RunStatus ClosedLoopStepper::accept(std::string& why) {
  if (try_status_ != RunStatus::Completed) {  // the adaptive integrator stopped at a limit event
    x_.swap(x_try_);
    why = try_why_;
    return try_status_;
  }
  Trig trig_new;
  const RunStatus st = check(t0_ + t_try_, q_try_, dq_try_, x_try_, trig_new, why);
  x_.swap(x_try_);  // the controller state advances even when the step fails
  if (st != RunStatus::Completed) return st;
  q_ = q_try_;
  dq_ = dq_try_;
  trig_ = trig_new;
  t_ref_ = t_try_;
  if (try_full_ && on_grid_)
    ++n_;
  else
    on_grid_ = false;
  return st;
}

RunStatus ClosedLoopStepper::advance(std::string& why) {
  if (table_ && on_grid_ && n_ >= table_->steps())
    throw std::out_of_range("ClosedLoopStepper::advance: past the end of the run");
  integrate(opt_.dt_s);
  return accept(why);
}

// H dtheta+ = H dtheta- + J_T^T P: the impulse's momentum in theta (the pinned
// foot's impulsive reaction acts at the pivot and does no work in theta).
void ClosedLoopStepper::apply_impulse(const Vec2& P) {
  if (P[0] == 0.0 && P[1] == 0.0) return;
  Dynamics d;
  Model::dynamics_with(plant_at(time()).inertial, s_.plant->gravity(), trig_, absolute_of(dq_), d);
  dq_ += to_relative(SpdFactor(d.H).solve(Model::jacobian_from(push_coef_, trig_).transpose() * P));
}

// With a push F the momentum balance is M (a_com + g) = F_ground + F.
Vec2 ClosedLoopStepper::ground_reaction() const {
  const Vec2 f =
      biped::ground_reaction(ev_.inertial, s_.plant->gravity(), ev_.trig, absolute_of(dq_), absolute_of(ev_.ddq));
  return pushing_ ? Vec2(f - push_f_) : f;
}

bool ClosedLoopStepper::contact_violated(const Vec2& f, std::string& why) const {
  if (!check_contact(f, opt_.contact.mu).violated()) return false;
  why = contact_violation_text(f, opt_.contact.mu, ev_.t);
  return true;
}

Sample ClosedLoopStepper::sample() const {
  const StepEvaluation& ev = ev_;
  Sample sm;
  sm.t = ev.t;
  sm.q = in_controller_labels(q_);
  sm.dq = in_controller_labels(dq_);
  sm.qd = ev.ref->q;
  sm.dqd = ev.ref->dq;
  sm.tau_q = lagging_ ? Vec5(torque_labels_ * ev.control.tau_q) : ev.control.tau_q;
  sm.s = ev.control.s;
  sm.upsilon_hat = ev.control.upsilon_hat;
  sm.upsilon =
      in_controller_labels(ev.ddq) - ev.control.U;  // q_dd = H^-1(tau - B - G) + Upsilon and H^-1(tau - B - G) = U
  sm.e_hat = ev.control.e_hat;
  sm.wnn_weight_norm = ev.control.wnn_weight_norm;
  sm.grf = ground_reaction();
  sm.saturated = ev.saturated;
  sm.hip = Model::position_from(hip_coef_, ev.trig);
  sm.swing_foot = Model::position_from(foot_coef_, ev.trig);
  return sm;
}

RunStatus ClosedLoopStepper::check(double t, const Vec5& q, const Vec5& dq, std::span<const double> x, Trig& trig,
                                   std::string& why) const {
  return check_state(opt_, hip_coef_, t, q, dq, x, trig, why);
}

RunStatus ClosedLoopStepper::check_state(const SimOptions& opt, const Vec5& hip_coef, double t, const Vec5& q,
                                         const Vec5& dq, std::span<const double> x, Trig& trig, std::string& why,
                                         int time_digits) {
  if (!(q.allFinite() && dq.allFinite() && all_finite(x))) {
    why = fmt::format("non-finite state at t = {:.{}f} s", t, time_digits);
    return RunStatus::NonFinite;
  }
  for (int i = 0; i < 5; ++i)
    if (q[i] < opt.limits.lower[i] || q[i] > opt.limits.upper[i]) {
      why = fmt::format("joint q{} = {:.4f} rad left its range [{}, {}] at t = {:.{}f} s", i, q[i], opt.limits.lower[i],
                        opt.limits.upper[i], t, time_digits);
      return RunStatus::JointLimit;
    }
  trig = Trig::of(absolute_of(q));  // also the next step's stage-1 trig
  const Vec2 hip = Model::position_from(hip_coef, trig);
  if (hip[1] <= opt.min_hip_height_m) {
    why = fmt::format("hip height {:.4f} m reached the limit {} m at t = {:.{}f} s", hip[1], opt.min_hip_height_m, t,
                      time_digits);
    return RunStatus::HipOnGround;
  }
  return RunStatus::Completed;
}

RunResult simulate(const ClosedLoopSetup& setup, const InitialState& x0, const SimOptions& opt) {
  ClosedLoopStepper st(setup, opt);  // validates the setup and the options
  const std::size_t n_steps = st.total_steps();
  const auto every = static_cast<std::size_t>(opt.record_every);

  RunResult res;
  res.controller = setup.controller->name();
  res.integrator = opt.integrator;
  if (opt.record) res.trajectory.reserve(n_steps / every + 2);  // appending below never reallocates
  MetricsAccumulator metrics(opt.contact);

  std::string why;
  res.status = st.reset(x0, why);
  if (!res.ok()) {
    res.reason = "initial state: " + why;
    res.metrics = metrics.result();
    return res;
  }
  auto finish = [&] {
    const auto xs = st.controller_state();
    res.final_controller_state.assign(xs.begin(), xs.end());
    res.metrics = metrics.result();
    if (const BdfIntegrator* a = st.adaptive_integrator()) res.integrator_stats = a->stats();
    res.event_time_s = st.event_time();
  };

  for (std::size_t n = 0; n <= n_steps; ++n) {
    if (opt.stop && opt.stop->load(std::memory_order_relaxed)) throw StopRequested();
    const double t = st.time();
    const bool last = n == n_steps;
    // Stage 1 (also the sample at t): controller at the current state.
    st.evaluate();
    const Sample sample = st.sample();
    metrics.add(sample);
    const bool recorded = opt.record && (n % every == 0 || last);
    if (recorded) res.trajectory.samples.push_back(sample);
    res.end_time_s = t;
    res.steps = n;
    if (opt.stop_on_contact_violation && st.contact_violated(sample.grf, why)) {
      if (opt.record && !recorded) res.trajectory.samples.push_back(sample);
      res.status = RunStatus::ContactLost;
      res.reason = why;
      res.metrics = metrics.result();
      if (const BdfIntegrator* a = st.adaptive_integrator()) res.integrator_stats = a->stats();
      return res;
    }
    if (last) {
      finish();
      break;
    }
    res.status = st.advance(why);
    if (!res.ok()) {
      res.reason = why;
      finish();
      return res;  // keeps everything recorded up to t
    }
  }
  return res;
}

}  // namespace biped
