#pragma once
// Walking: single-support phases joined by rigid impacts (MODEL.md §8).
//
// Each step: the continuous closed loop (true plant via TruePlant, the
// controller on the nominal Model) is integrated with fixed-step RK4 until
// touchdown, the swing foot of the TRUE robot reaching y = 0 while moving down
// after mid-step (hip past the stance foot). The touchdown time is located
// inside the RK4 step by the Illinois method on sigma -> y_foot(RK4 step of
// size sigma from the step's start), i.e. on the integrator's own solution,
// to |dt| < event_tol_s. A crossing that starts and ends above ground within
// one step is caught by the cubic Hermite interpolant of the foot height
// (positions and velocities at both ends). Then the impact map of the TRUE
// model at that time, relabelling, and the next step.
//
// The run ends with a status and reason on a fall (hip below a threshold, the
// swing foot deep below ground before mid-step, a knee hyperextended), an
// invalid impact (ground pulling, slipping, old stance foot not lifting), a
// step that never ends, or a non-finite state. What was recorded is kept.
#include <string>
#include <vector>

#include "biped/control/output_tracking.hpp"
#include "biped/gait/clock_gait.hpp"
#include "biped/gait/phase_gait.hpp"
#include "biped/model/impact.hpp"
#include "biped/plant/true_plant.hpp"

namespace biped {

enum class ReferenceKind { Phase, Clock };
const char* to_string(ReferenceKind k);

struct WalkOptions {
  double dt_s = 1e-3;
  int max_steps = 50;
  double max_time_s = 60.0;
  double mu = 0.7;                  // friction coefficient, impacts and stance contact
  double min_hip_height_m = 0.40;   // fall below this
  double knee_min_rad = -0.05;      // q1, q4 below this: knee hyperextended (fall)
  double scuff_report_m = 1e-4;     // swing foot lower than -this before mid-step: scuff reported
  double scuff_fall_m = 0.01;       // lower than -this: fall
  double max_step_time_s = 2.0;     // a step longer than this: stalled
  double event_tol_s = 1e-12;
  bool reset_integral_at_impact = true;
  bool stop_on_invalid_impact = true;
  bool record = true;
  int record_every = 1;
  std::vector<std::string> problems(const std::string& prefix = "") const;
};

struct WalkSetup {
  const Model* nominal = nullptr;
  const TruePlant* plant = nullptr;
  const OutputTrackingController* controller = nullptr;
  ReferenceKind reference = ReferenceKind::Phase;
  const PhaseGait* phase = nullptr;   // for Phase
  const ClockGait* clock = nullptr;   // for Clock
};

struct StepStats {
  int index = 0;
  double t_start_s = 0.0, duration_s = 0.0;
  double length_m = 0.0;    // landing foot x relative to the stance foot (true robot)
  double speed_mps = 0.0;   // length / duration
  Vec2 impulse = Vec2::Zero();  // N s
  double ke_before_J = 0.0, ke_after_J = 0.0;
  bool impact_valid = false;
  std::string impact_problem;
  double max_abs_y = 0.0;         // max |y| over the step (rad)
  double max_abs_y_late = 0.0;    // over tau > 0.25 (after the impact transient)
  double min_foot_before_mid_m = 0.0;  // lowest swing-foot height before mid-step
  bool scuffed = false;
  double min_normal_force_N = 0.0, max_friction_ratio = 0.0;
  Vec5 q_plus = Vec5::Zero(), dq_plus = Vec5::Zero();  // after impact + relabel
  double x_stance_world_m = 0.0;
  double momentum_error = 0.0;  // |L+ - L-| about the impact point (should be ~1e-12)
};

// One recorded sample (world coordinates: the ground is y = 0, x forward).
struct WalkRow {
  double t = 0.0;
  int step = 0;
  double tau = 0.0;
  Vec5 q, dq;
  Vec4 u, y;
  Vec2 grf;
  Vec2 stance_foot, stance_knee, hip, torso_top, swing_knee, swing_foot;
};

enum class WalkStatus { Completed, Fell, InvalidImpact, Stalled, NonFinite };
const char* to_string(WalkStatus s);

struct WalkResult {
  WalkStatus status = WalkStatus::Completed;
  std::string reason;
  double end_time_s = 0.0;
  std::vector<StepStats> steps;
  std::vector<WalkRow> rows;
  int scuff_count = 0;
  Vec5 q_final = Vec5::Zero(), dq_final = Vec5::Zero();
  bool ok() const { return status == WalkStatus::Completed; }
  double distance_m() const;
  double mean_speed_mps() const;  // distance / time of the completed steps
};

// Starting state on the reference at its start (tau = 0 / t = 0), with the
// ankle rate scaled from the reference so the robot moves forward.
void initial_state_for_walk(const WalkSetup& setup, double phase_rate_per_s, Vec5& q, Vec5& dq);

WalkResult simulate_walk(const WalkSetup& setup, const Vec5& q0, const Vec5& dq0, const WalkOptions& opt);

}  // namespace biped
