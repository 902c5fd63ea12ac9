// The stepper's sampled mode (sim/stepper.hpp): the controller once per sample
// at what its sensors report, the torque held (through the motors) over the
// sample, and a walk's touchdown inside a sample (the rest of the sample held,
// the controller in the last step's labels until it sees the impact).
#include <fmt/format.h>
#include <stdexcept>

#include "biped/sim/stepper.hpp"
#include "stepper_detail.hpp"

namespace biped {

using stepper_detail::absolute_of;

// The controller at the sensors' (q, dq), in its own labels (walking: the last
// step's until it has seen the touchdown), with its nominal model and its (phase)
// reference there; the motors' torque at the sample's start and the true robot's
// acceleration under it at the true state (sim/sensing.hpp).
void ClosedLoopStepper::evaluate_sensed(double t_ref) {
  const double t = t0_ + t_ref;
  ev_.t = t;
  const PlantTerms& pt = plant_at(t);
  const Vec5 q = in_controller_labels(q_), dq = in_controller_labels(dq_);
  q_m_ = q;
  dq_m_ = dq;
  if (sensors_) sensors_->measure(q, dq, q_m_, dq_m_);
  const GaitSample& ref = table_ && on_grid_ ? table_->start(n_) : source_at(t_ref, q_m_, dq_m_, ref1_);
  ev_.ref = &ref;
  dynamics(pt, Trig::of(absolute_of(q_m_)), dq_m_, ev2_, true);  // the nominal model where the controller thinks it is
  ev_.nominal = ev2_.nominal;
  dynamics(pt, ev_.trig, dq_, ev_, false);  // the true robot where it is
  const ControlContext ctx{t_ref, &q_m_, &dq_m_, &ref, &ev_.nominal};
  s_.controller->compute(ctx, x_, ev_.control, k1_);
  if (lagging_) ev_.control.tau_q = torque_labels_ * ev_.control.tau_q;  // to the motors, in the robot's labels
  saturate(ev_);
  if (actuators_) {
    actuators_->command(ev_.control.tau_q);
    ev_.control.tau_q = actuators_->torque_at(0.0);  // what the motors deliver at t_k (the recorded torque)
  }
  ev_.ddq = plant_acceleration(SpdFactor(ev_.truth.H), ev_.truth, ev_.trig, joint_torque(ev_.control.tau_q, dq_),
                               pt.disturbance);
}

void ClosedLoopStepper::evaluate_held(double h) {
  if (opt_.mode != SimMode::Sampled) throw std::logic_error("ClosedLoopStepper::evaluate_held: sampled mode only");
  ev_.trig = trig_;
  hold_pushes(h);
  held_ = true;
  const double t = time();
  ev_.t = t;  // ev_.ref stays the sample's (held with its torque)
  const PlantTerms& pt = plant_at(t);
  dynamics(pt, ev_.trig, dq_, ev_, false);
  if (actuators_) ev_.control.tau_q = actuators_->torque_at(t - sample_start_);
  ev_.ddq = plant_acceleration(SpdFactor(ev_.truth.H), ev_.truth, ev_.trig, joint_torque(ev_.control.tau_q, dq_),
                               pt.disturbance);
  ev_.inertial = pt.inertial;
}

RunStatus ClosedLoopStepper::continue_after_impact(const InitialState& x0, double plant_time, const Mat5& R,
                                                   std::string& why) {
  if (opt_.mode != SimMode::Sampled || adaptive_)
    throw std::logic_error("ClosedLoopStepper::continue_after_impact: sampled mode with rk4 only");
  Mat5 P = R;  // torques move with the joints (rows 1..4 of R, a signed permutation); row 0 is unactuated
  P.row(0).setZero();
  ev_.control.tau_q = P * ev_.control.tau_q;
  if (actuators_) actuators_->relabel(P);
  if (lagging_) relabel_controller();  // a touchdown before the controller saw the last: it catches up first
  // The controller keeps the last step's labels until relabel_controller(): R maps the robot's to them (R R = I).
  lagging_ = true;
  labels_ = R;
  torque_labels_ = P;
  n_ = 0;
  t_ref_ = 0.0;
  t0_ = plant_time;
  on_grid_ = false;  // the rest of the sample, then samples h apart from its end
  q_ = x0.q;
  dq_ = x0.dq;
  return check(plant_time, q_, dq_, x_, trig_, why);
}

void ClosedLoopStepper::relabel_controller() {
  if (!lagging_) return;
  if (sensors_) sensors_->relabel(labels_);
  lagging_ = false;
}

std::size_t ClosedLoopStepper::sensor_delay_samples() const { return sensors_ ? sensors_->delay_samples() : 0; }

// Zero-order hold of tau over the sample; plant RK4 with substeps; the
// adaptation by one forward-Euler step of the sample.
void ClosedLoopStepper::sampled_step(double h) {
  if (actuators_) {  // the motors' torque at each stage's time since the sample's start
    const Actuators& m = *actuators_;
    const double t_k = sample_start_;
    return sampled_step_with(h, [&m, t_k](double t) { return m.torque_at(t - t_k); });
  }
  const Vec5 tau = ev_.control.tau_q;
  sampled_step_with(h, [&tau](double) -> const Vec5& { return tau; });
}

// tau_at(t): the plant's torque at plant time t inside the sample.
template <typename TauAt>
void ClosedLoopStepper::sampled_step_with(double h, const TauAt& tau_at) {
  const double hs = h / opt_.substeps;
  const double t = t0_ + t_ref_;
  struct Rhs {
    Rhs(ClosedLoopStepper& s, const TauAt& u, double tm, double te) : st(s), tau_at(u), t_mid(tm), t_end(te) {}
    ClosedLoopStepper& st;
    const TauAt& tau_at;
    double t_mid, t_end;
    Trig trig[3];
    void position(int k, const Vec5& q) { trig[k - 2] = Trig::of(absolute_of(q)); }
    Vec5 stage(int k, const Vec5&, const Vec5& v, std::span<const double>, std::span<double>) {
      const double ts = k == 4 ? t_end : t_mid;
      return st.held_acceleration(ts, trig[k - 2], v, tau_at(ts));
    }
  };
  q_try_ = q_;
  dq_try_ = dq_;
  for (int k = 0; k < opt_.substeps; ++k) {
    const double ts = t + k * hs;
    // The first substep starts at the sample, whose acceleration under its torque the evaluation has.
    const Vec5 a1 = k == 0 ? ev_.ddq : held_acceleration(ts, Trig::of(absolute_of(q_try_)), dq_try_, tau_at(ts));
    Rhs rhs(*this, tau_at, ts + 0.5 * hs, ts + hs);
    rk4_step(rhs, hs, q_try_, dq_try_, a1, {}, {}, work_, q_try_, dq_try_, {});
  }
  // Adaptation: forward Euler per sample; held (the rest of a sample after a walking impact) it stays.
  for (int i = 0; i < nx_; ++i) x_try_[i] = held_ ? x_[i] : x_[i] + h * k1_[i];
}

}  // namespace biped
