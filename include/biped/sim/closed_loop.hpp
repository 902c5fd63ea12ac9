#pragma once
// The closed-loop simulator for the single-support experiment (docs/MODEL.md §7),
// and the engine walking runs on (walk/walk.hpp: the same stepper, a touchdown
// event and the impact map).
//
// Fixed-step classical RK4 (sim/integrator.hpp), h = 1 ms by default, or CVODE's
// error-controlled BDF (sim/adaptive.hpp; its own steps, its dense output on the
// grid t_k = k dt_s, limit events located by root finding), in one of two modes:
//  - Continuous: the controller and its adaptation are part of the ODE and are
//    evaluated at every RK4 stage (what a Simulink fixed-step run does).
//  - Sampled: the controller runs once per sample, its torque is held over the
//    sample (zero-order hold, as on a real robot), its adaptive state advances
//    by one forward-Euler step, and the plant is integrated with RK4 over
//    `substeps` sub-intervals (or by the BDF from sample to sample).
//
// The plant is the true robot (TruePlant); the controller sees only the nominal
// Model. A run ends early, with a status and the time, on a non-finite state,
// a joint leaving its range, or the hip reaching the ground; what was recorded
// up to then is kept.
#include <atomic>
#include <limits>
#include <stdexcept>
#include <string>

#include "biped/control/controller.hpp"
#include "biped/gait/clock_gait.hpp"
#include "biped/model/defaults.hpp"
#include "biped/plant/true_plant.hpp"
#include "biped/sim/adaptive.hpp"
#include "biped/sim/environment.hpp"
#include "biped/sim/integrator.hpp"
#include "biped/sim/metrics.hpp"
#include "biped/sim/reference_source.hpp"
#include "biped/sim/reference_table.hpp"
#include "biped/sim/sensing.hpp"
#include "biped/sim/trajectory.hpp"

namespace biped {

enum class SimMode { Continuous, Sampled };
const char* to_string(SimMode m);
bool sim_mode_from_string(const std::string& s, SimMode& out);

struct JointLimits {
  // Relative joints q0..q4 (rad). Knees (q1, q4) may not hyperextend past the lower bound.
  Vec5 lower = Eigen::Map<const Vec5>(defaults::kJointLower);
  Vec5 upper = Eigen::Map<const Vec5>(defaults::kJointUpper);
};

// The adaptive integrator's tolerance ranges (SimOptions::rtol, atol).
inline constexpr double kMinRtol = 1e-14, kMaxRtol = 1e-2, kMaxAtol = 1.0;

struct SimOptions {
  SimMode mode = SimMode::Continuous;
  double dt_s = 1e-3;       // RK4 step (continuous) or sample time (sampled)
  double duration_s = 0.6;  // the paper's single step
  int substeps = 1;         // plant RK4 steps per sample (sampled mode)
  Integrator integrator = Integrator::Rk4;
  // The adaptive integrator's local error control and step bound (unused by RK4):
  // rtol relative, atol absolute in each state's unit (rad, rad/s, the controller
  // state's), at most max_steps accepted steps per run (then status step_limit).
  double rtol = 1e-10;
  double atol = 1e-12;
  int max_steps = 1000000;
  // Record every n-th step into RunResult::trajectory; record = false records
  // nothing (a campaign that needs only the metrics). The metrics (RunResult::
  // metrics) are accumulated at every step either way.
  int record_every = 1;
  bool record = true;
  JointLimits limits{};
  double min_hip_height_m = 0.0;
  // Actuator limits |u_l| <= torque_limit_l (N m); infinite by default. The
  // applied torque is saturated; the controller is not told (as on a robot).
  Vec4 torque_limit = Vec4::Constant(std::numeric_limits<double>::infinity());
  // Stance-foot contact: the pinned-foot model is valid while F_y >= 0 and
  // |F_x| <= mu F_y. Violations are always measured and reported; with
  // stop_on_contact_violation the run also ends there with status ContactLost.
  ContactLimits contact{};
  bool stop_on_contact_violation = false;
  // Sensors and actuators (sim/sensing.hpp; the scenario's `sensing:` and
  // `actuation:` sections): off by default. Their noise streams come from noise_seed.
  SensingOptions sensing{};
  ActuationOptions actuation{};
  std::uint64_t noise_seed = 1;
  // Force pulses on the true torso (sim/environment.hpp; the scenario's
  // `environment.pushes`): none by default. RK4 only.
  std::vector<Push> pushes;
  // Stop token, read once per integration step: once true, simulate() throws
  // StopRequested (a caller abandoning a long run: the Python package's Ctrl-C).
  const std::atomic<bool>* stop = nullptr;
  std::vector<std::string> problems(const std::string& prefix = "") const;
};

// A run abandoned through SimOptions::stop or WalkOptions::stop; it has no result.
struct StopRequested : std::runtime_error {
  StopRequested() : std::runtime_error("run stopped on request") {}
};

// StepLimit and IntegratorFailed: the adaptive integrator's (more than max_steps; CVODE gave up).
enum class RunStatus { Completed, NonFinite, JointLimit, HipOnGround, ContactLost, StepLimit, IntegratorFailed };
const char* to_string(RunStatus s);

struct RunResult {
  std::string controller;
  RunStatus status = RunStatus::Completed;
  double end_time_s = 0.0;  // time of the last recorded state
  std::string reason;       // empty when Completed
  std::size_t steps = 0;    // grid steps of dt_s (cvode_bdf: its own steps are integrator_stats.steps)
  Trajectory trajectory;
  RunMetrics metrics;                          // of every grid sample up to end_time_s, whatever was recorded
  std::vector<double> final_controller_state;  // adaptive state x at end_time_s
  // What integrated the run, the adaptive integrator's work (zero under RK4) and,
  // when a limit event or a non-finite closed loop ended the run, its time, located
  // to 1e-12 s (NaN otherwise; end_time_s stays the last grid sample before it).
  Integrator integrator = Integrator::Rk4;
  IntegratorStats integrator_stats{};
  double event_time_s = std::numeric_limits<double>::quiet_NaN();
  bool ok() const { return status == RunStatus::Completed; }
};

struct InitialState {
  Vec5 q, dq;
};

// Everything a run needs, by reference; nothing here is modified except the
// reference source's own state.
struct ClosedLoopSetup {
  const Model* nominal = nullptr;
  const TruePlant* plant = nullptr;
  const ClockGait* reference = nullptr;  // the clock reference; or null with a reference_source
  const Controller* controller = nullptr;
  // Optional warm start of the controller's adaptive state (size state_size());
  // empty: the controller's own initial_state().
  std::span<const double> controller_initial_state{};
  // Optional reference sampled beforehand (ReferenceTable of `reference` at
  // this run's step; shared by runs that differ only in controller or plant).
  // Null, or a table that does not serve this run: the run samples its own.
  const ReferenceTable* reference_table = nullptr;
  // Optional reference computed at every RK4 stage from the stage's state
  // (walking's phase reference); replaces `reference` and the table.
  ReferenceSource* reference_source = nullptr;
};

// The initial state on the reference: q(0) = q_d(0), dq(0) = dq_d(0).
InitialState initial_state_on_reference(const ClockGait& ref);

RunResult simulate(const ClosedLoopSetup& setup, const InitialState& x0, const SimOptions& opt);

}  // namespace biped
