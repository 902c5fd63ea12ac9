#pragma once
// The closed loop one integration step at a time: what simulate() runs, what
// walking runs (walk/walk.hpp: steps, a touchdown search with partial steps, a
// restart at the post-impact state), exposed for benchmarks and tests.
//
// All buffers are allocated by the constructor; reset(), restart(),
// evaluate(), integrate(), accept(), advance() and sample() never allocate
// (tests/test_no_alloc.cpp). Failure reasons are formatted only when a run fails.
//
// Under the adaptive integrator (SimOptions::integrator = CvodeBdf,
// src/sim/stepper_adaptive.cpp) integrate(h) takes CVODE's own steps until
// t + h is covered and reads the trial state from its dense output. In
// continuous mode one solution runs from reset() / restart() on (the grid times
// do not restart it); in sampled mode it restarts at every sample (the held
// torque jumps there). The limit checks are its root functions: a step that
// crosses one stops at the root, located to 1e-12 s (event_time()), and
// accept() fails with the check's status. An Event (walking's touchdown) is one
// more root function: integrate() stops at its root and accept() moves there.
//
// Two clocks: the reference's (step_time(): what the controller sees, 0 at
// reset() and at every restart()) and the plant's (time(): the true robot's
// torso mass and disturbance; it runs on across restarts). In single support
// they are the same.
//
// The reference at each RK4 stage comes from a ReferenceTable (the clock
// reference: the setup's table, or one the stepper samples at construction;
// off the table's times, after a partial step, the gait itself) or, when the
// setup brings one, from a ReferenceSource asked at every stage
// with the stage's state. Time-dependent plant terms that do not depend on the
// state are evaluated once per distinct time: the disturbance torque and the
// true torso mass from a small cache keyed by the exact plant time, reused by
// the RK4 stages that share it (stages 2 and 3 at t + h/2, stage 4 at
// t_{n+1} = (n + 1) h and the next step's stage 1).
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "biped/numerics/spd_solve.hpp"
#include "biped/sim/closed_loop.hpp"
#include "biped/sim/integrator.hpp"

namespace biped {

// Everything evaluated at one (t, q, dq, x): the closed-loop right-hand side.
struct StepEvaluation {
  double t = 0.0;                   // plant time
  const GaitSample* ref = nullptr;  // the reference at t (in the stepper's table or buffer)
  Trig trig;
  RelativeDynamics nominal;  // the controller's model, in q (what ControlContext carries)
  Dynamics truth;            // the true robot, in absolute angles (solved there: no S^T H S)
  ControlOutput control;
  Vec5 ddq = Vec5::Zero();     // true acceleration
  unsigned saturated = 0;      // bit l: u_{l+1} was clipped
  Model::Inertial inertial{};  // the true robot's constants at t (set by evaluate(), not by the RK4 stages)
};

class ClosedLoopStepper {
 public:
  // A root function of the adaptive integrator beside the limits: a root where
  // value() falls through zero (the swing foot's height at a touchdown).
  struct Event {
    virtual ~Event() = default;
    virtual double value(double t_ref, const Vec5& q, const Vec5& dq) const = 0;
  };

  // Throws std::invalid_argument for an incomplete setup or invalid options.
  ClosedLoopStepper(const ClosedLoopSetup& setup, const SimOptions& opt);
  ~ClosedLoopStepper();
  ClosedLoopStepper(const ClosedLoopStepper&) = delete;
  ClosedLoopStepper& operator=(const ClosedLoopStepper&) = delete;

  // Back to t = 0 at x0 with the controller state of the setup (warm start) or
  // the controller's initial_state(). Returns Completed, or why x0 is invalid.
  // Throws std::invalid_argument when the warm start has the wrong size.
  RunStatus reset(const InitialState& x0, std::string& why);
  // A new start at x0 (walking: the post-impact state) at plant time
  // `plant_time`: the reference's clock restarts at 0, the controller state
  // stays (change it through controller_state_mut() before).
  RunStatus restart(const InitialState& x0, double plant_time, std::string& why);

  // Sampled mode through a walking impact (walk/walk.hpp, docs/WALKING.md
  // "Sampled control and sensing"): the zero-order hold runs on across a
  // touchdown, so the control samples stay on one clock. continue_after_impact()
  // starts the reference's clock again at x0 (the robot relabelled by the leg
  // exchange R) as restart() does, but the sample in progress goes on: the held
  // torque and the motors' state move to the new labels (R's joint rows), the
  // noise streams run on, and the controller keeps the last step's labels: it
  // reads the sensors in them (R q), its torque goes to the motors through R,
  // until relabel_controller() (the walker calls it when the delayed sensors
  // report the touchdown) relabels the sensors' history too. evaluate_held(h)
  // evaluates the plant at the current state under the held torque, with no
  // control sample, for the h seconds left of the sample; the following
  // integrate(h) holds the controller state.
  RunStatus continue_after_impact(const InitialState& x0, double plant_time, const Mat5& R, std::string& why);
  void evaluate_held(double h);
  void relabel_controller();
  bool controller_lagging() const { return lagging_; }
  // v (the robot's labels) in the controller's: R v while it lags, else v.
  Vec5 in_controller_labels(const Vec5& v) const { return lagging_ ? Vec5(labels_ * v) : v; }
  // The sensors' delay in samples (0 without sensors).
  std::size_t sensor_delay_samples() const;

  // Closed loop at the current state (RK4 stage 1); read by sample(),
  // ground_reaction(), integrate() and advance().
  void evaluate();
  // One step of size h (0 < h <= dt_s) from the current state into trial_q(), trial_dq(): the current state does
  // not move, so it can be called again with another h (an event search).
  // evaluate() must have been called at the current state.
  void integrate(double h);
  // Moves to the last integrate()'s state after checking it. On failure the
  // plant state and time stay (as simulate() keeps the last valid state) and
  // the controller state has advanced, as simulate()'s final_controller_state
  // reports it.
  RunStatus accept(std::string& why);
  // integrate(dt_s) then accept(). Throws std::out_of_range past total_steps()
  // on a table's reference (the reference ends there).
  RunStatus advance(std::string& why);
  // evaluate() then advance().
  RunStatus step(std::string& why) {
    evaluate();
    return advance(why);
  }

  // The adaptive integrator's: an event to stop at (null: none), set before integrate().
  void set_event(const Event* e) { event_ = e; }
  // Whether the last integrate() stopped at the Event's root (trial_q() etc. there, at trial_time()).
  bool trial_at_event() const { return trial_at_event_; }
  double trial_time() const { return t_try_; }  // reference time of the last integrate()'s end
  // Plant time of the limit event or non-finite closed loop that failed the last
  // integrate() (NaN when none); adaptive integrator only.
  double event_time() const { return event_t_; }
  // The adaptive integrator (null under RK4): its stats, dense output and last step.
  const BdfIntegrator* adaptive_integrator() const;

  double time() const { return t0_ + t_ref_; }          // plant time
  double step_time() const { return t_ref_; }           // reference time (since reset() / restart())
  std::size_t step_index() const { return n_; }         // full steps since reset() / restart()
  std::size_t total_steps() const { return n_steps_; }  // steps of duration_s
  const Vec5& q() const { return q_; }
  const Vec5& dq() const { return dq_; }
  const Vec5& trial_q() const { return q_try_; }
  const Vec5& trial_dq() const { return dq_try_; }
  std::span<const double> controller_state() const { return x_; }
  std::span<double> controller_state_mut() { return x_; }
  const StepEvaluation& evaluation() const { return ev_; }
  // The true robot at t = 0 (its kinematics; lengths do not vary in time).
  const Model& true_model() const { return s_.plant->model_at_zero(); }

  // The closed loop as an ODE right-hand side anywhere (an adaptive integrator's
  // stages, sim/adaptive.hpp): continuous mode's q_dd and dx at reference time
  // t_ref and (q, dq, x), the reference from the gait (or the source) at t_ref.
  // Scratch only: evaluation() and the state do not change.
  Vec5 derivative(double t_ref, const Vec5& q, const Vec5& dq, std::span<const double> x, std::span<double> dx);
  // Sampled mode's plant: q_dd at (t_ref, q, dq) under the current evaluation's torque, held.
  Vec5 held_derivative(double t_ref, const Vec5& q, const Vec5& dq);

  // The pushes (sim/environment.hpp): a walk resolves the starts of its steps' pushes here.
  PushSchedule& push_schedule() { return pushes_; }
  // The push force held over the step from the current evaluation (zero when none).
  const Vec2& push_force() const { return push_f_; }

  // Ground reaction of the true robot at the current evaluation (linear momentum balance, sim/contact.hpp).
  Vec2 ground_reaction() const;
  // The recorded row of the current evaluation.
  Sample sample() const;
  // True (with the reason) when the contact force f violates the contact rule (sim/contact.hpp).
  bool contact_violated(const Vec2& f, std::string& why) const;

  // Whether (q, dq, x) at plant time t is a state a run may continue from
  // (finite, joints in their ranges, hip above its limit; why says what is
  // wrong), with the sines and cosines of its absolute angles into trig. The
  // check of every accepted step, here and in a batch (sim/batch.hpp).
  // The time is written with time_digits decimals (12 for a located event).
  static RunStatus check_state(const SimOptions& opt, const Vec5& hip_coef, double t, const Vec5& q, const Vec5& dq,
                               std::span<const double> x, Trig& trig, std::string& why, int time_digits = 6);

 private:
  struct PlantTerms {
    Vec5 disturbance;
    Model::Inertial inertial;
  };
  template <typename V>
  struct TimeCache {
    double t[3];
    V v[3];
    int next = 0;
  };
  const PlantTerms& plant_at(double t);
  // Plant dynamics at (trig, dq) with the true robot's terms pt of the
  // evaluation's time: nominal (if wanted, in q) and true (absolute) dynamics.
  void dynamics(const PlantTerms& pt, const Trig& trig, const Vec5& dq, StepEvaluation& ev, bool with_nominal);
  // The closed loop at reference time t_ref (plant time t0_ + t_ref).
  void evaluate_at(double t_ref, const GaitSample& ref, const Trig& trig, const Vec5& q, const Vec5& dq,
                   std::span<const double> x, StepEvaluation& ev, std::span<double> dx);
  // The true acceleration under the held torque tau at plant time t.
  Vec5 held_acceleration(double t, const Trig& trig, const Vec5& dq, const Vec5& tau);
  // The true acceleration under joint torque tau and disturbance d at trig, with the held push.
  Vec5 plant_acceleration(const SpdFactor& H, const Dynamics& d, const Trig& trig, const Vec5& tau,
                          const Vec5& disturbance) const;
  // The pushes' impulses and force over the next h seconds.
  void hold_pushes(double h);
  // The velocity jump of an impulse P at the torso's COM at the current state (sim/environment.hpp).
  void apply_impulse(const Vec2& P);
  // The torque limits on ev.control.tau_q (ev.saturated says which were clipped).
  void saturate(StepEvaluation& ev) const;
  // The torque on the joints: tau plus the joint friction at dq (sim/sensing.hpp), when there is one.
  Vec5 joint_torque(const Vec5& tau, const Vec5& dq) const;
  // evaluate() with sensors or motors: the controller at the measured state (sim/sensing.hpp).
  void evaluate_sensed(double t_ref);
  const GaitSample& source_at(double t_ref, const Vec5& q, const Vec5& dq, GaitSample& buffer) {
    source_->at(t_ref, q, dq, buffer);
    return buffer;
  }
  template <typename RefAt>
  void continuous_step(double h, double t_end, const RefAt& ref);
  void sampled_step(double h);
  template <typename TauAt>
  void sampled_step_with(double h, const TauAt& tau_at);
  RunStatus check(double t, const Vec5& q, const Vec5& dq, std::span<const double> x, Trig& trig,
                  std::string& why) const;
  // The adaptive integrator's path (src/sim/stepper_adaptive.cpp).
  struct AdaptiveLoop;         // the closed loop (or the held plant) as its OdeSystem, the limits as its events
  struct AdaptiveLoopDelete {  // defined where AdaptiveLoop is complete
    void operator()(AdaptiveLoop* a) const;
  };
  void make_adaptive();
  void adaptive_step(double h);
  void adaptive_outcome(BdfIntegrator::Result r, double t_ref);

  ClosedLoopSetup s_;
  SimOptions opt_;
  int nx_ = 0;
  std::size_t n_steps_ = 0;
  Vec5 hip_coef_, foot_coef_;                         // true robot kinematics (lengths do not vary in time)
  std::unique_ptr<ReferenceTable> own_table_;         // when the setup brings none that serves
  const ReferenceTable* table_ = nullptr;             // the clock reference's fast path (null with a source)
  std::optional<ClockReferenceSource> clock_source_;  // the clock reference off the table's times
  ReferenceSource* source_ = nullptr;
  TimeCache<PlantTerms> plant_cache_;
  std::size_t n_ = 0;
  double t_ref_ = 0.0, t0_ = 0.0;  // reference time of the current state; plant time at its start
  bool on_grid_ = true;            // t_ref_ == n_ dt_s (no partial step accepted since the start)
  Vec5 q_ = Vec5::Zero(), dq_ = Vec5::Zero();
  Trig trig_;  // of the current q
  std::vector<double> x_, k1_;
  // The last integrate(): its state, reference time and whether it was a full step.
  Vec5 q_try_ = Vec5::Zero(), dq_try_ = Vec5::Zero();
  std::vector<double> x_try_;
  double t_try_ = 0.0;
  bool try_full_ = false;
  Rk4Work work_;
  GaitSample ref1_, ref2_;  // a source's references: stage 1, and stages 2..4
  StepEvaluation ev_, ev2_;
  // The adaptive integrator's state: its solution (continuous: since the last
  // reset() / restart()), the last integrate()'s failure and event.
  std::unique_ptr<AdaptiveLoop, AdaptiveLoopDelete> adaptive_;
  bool adaptive_started_ = false;
  RunStatus try_status_ = RunStatus::Completed;
  std::string try_why_;
  double event_t_ = std::numeric_limits<double>::quiet_NaN();
  const Event* event_ = nullptr;
  bool trial_at_event_ = false;
  // Sensors and motors (sim/sensing.hpp): present when set; the measured state of the last evaluate().
  std::optional<Sensors> sensors_;
  std::optional<Actuators> actuators_;
  bool friction_ = false;
  Vec5 q_m_ = Vec5::Zero(), dq_m_ = Vec5::Zero();
  // Sampled mode: the plant time of the last control sample; whether the evaluation holds its torque (no sample).
  double sample_start_ = 0.0;
  bool held_ = false;
  // Walking, sampled: the controller still in the last step's labels (labels_ = R; torques through torque_labels_).
  bool lagging_ = false;
  Mat5 labels_ = Mat5::Identity(), torque_labels_ = Mat5::Identity();
  // Pushes: the schedule, the true torso COM's coefficients, the force held over the step from the last evaluate().
  PushSchedule pushes_;
  Vec5 push_coef_ = Vec5::Zero();
  Vec2 push_f_ = Vec2::Zero();
  bool pushing_ = false;
};

}  // namespace biped
