#pragma once
// Walking: single-support phases joined by rigid impacts (docs/MODEL.md §8).
//
// Each step: the continuous closed loop of single support (ClosedLoopStepper,
// sim/stepper.hpp: the true plant via TruePlant solved in absolute angles, the
// controller on the nominal Model, the integrator of WalkOptions::integrator)
// on the step's reference (phase or clock, with the post-impact blend, asked
// at every RK4 stage) is integrated with fixed steps until touchdown, the
// swing foot of the TRUE robot reaching y = 0 while moving down after mid-step
// (hip past the stance foot). The touchdown time is located inside the step by
// the Illinois method on sigma -> y_foot(the stepper's partial step of size
// sigma from the step's start), i.e. on the integrator's own solution, to
// |dt| < event_tol_s. A crossing that starts and ends above ground within one
// step is caught by the cubic Hermite interpolant of the foot height
// (positions and velocities at both ends). Then the impact map of the TRUE
// model at that time, relabelling, and the stepper restarts at the
// post-impact state (the plant's time runs on, the reference's restarts).
//
// The run ends with a status and reason on a fall (hip below a threshold, the
// swing foot deep below ground before mid-step, a knee hyperextended), an
// invalid impact (ground pulling, slipping, old stance foot not lifting), a
// step that never ends, a non-finite state, or (optionally) a stance-contact
// violation. What was recorded is kept.
#include <atomic>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "biped/control/controller.hpp"
#include "biped/gait/bezier_gait.hpp"
#include "biped/gait/clock_gait.hpp"
#include "biped/gait/phase_gait.hpp"
#include "biped/model/defaults.hpp"
#include "biped/model/impact.hpp"
#include "biped/plant/true_plant.hpp"
#include "biped/sim/closed_loop.hpp"
#include "biped/sim/environment.hpp"
#include "biped/sim/sensing.hpp"
#include "biped/sim/integrator.hpp"
#include "biped/sim/metrics.hpp"

namespace biped {

// Phase: PhaseGait (hip progress); Clock: ClockGait (time); Bezier: BezierGait (theta = c . q).
enum class ReferenceKind { Phase, Clock, Bezier };
const char* to_string(ReferenceKind k);

struct WalkOptions {
  // The closed loop's own options, as single support's (sim/closed_loop.hpp): the
  // walk reads sim.mode (continuous: the controller inside every RK4 stage; sampled:
  // once per dt_s, held, its samples on one clock across the touchdowns, docs/WALKING.md
  // "Sampled control and sensing"), sim.dt_s, sim.substeps, sim.integrator (rk4 only),
  // sim.torque_limit (in single and double support), sim.sensing, sim.actuation (in the
  // step's coordinates, sampled mode) and sim.noise_seed. The rest of sim (duration,
  // joint limits, hip height, contact, recording, pushes, stop) is the walk's own below.
  SimOptions sim{};
  int max_steps = 50;
  double max_time_s = 60.0;
  double mu = defaults::kFriction;  // friction coefficient, impacts and stance contact
  double min_hip_height_m = 0.40;   // fall below this
  double knee_min_rad = -0.05;      // q1, q4 below this: knee hyperextended (fall)
  double scuff_report_m = 1e-4;     // swing foot lower than -this before mid-step: scuff reported
  double scuff_fall_m = 0.01;       // lower than -this: fall
  double max_step_time_s = 2.0;     // a step longer than this: stalled
  double event_tol_s = 1e-12;
  bool reset_integral_at_impact = true;
  bool stop_on_invalid_impact = true;
  // End the walk (status ContactLost) at the first stance-contact sample outside
  // the limits (F_y < 0 or |F_x| > mu F_y); false: the violation is only reported.
  bool stop_on_contact_violation = false;
  bool record = true;
  int record_every = 1;
  // Post-impact reference blend (PostImpactBlend below), over this much phase
  // after each impact; 0 = off (the paper's approach: the controller sees the
  // full output jump at once).
  double post_impact_blend_tau = 0.0;
  // Double support (gait.double_support_fraction > 0), the named approximation: the
  // largest rear-foot impulse (N s) a two-foot touchdown may carry outside the friction
  // cone or pulling and still keep the rear foot down (model/double_support.hpp), no
  // micro-impacts; 0 = exact contact (model/contact_lcp.hpp).
  double double_support_pull_tol_Ns = 0.0;
  // Exact contact in double support: more changes of the feet's contact modes than
  // this after one touchdown end the walk with status Zeno (docs/WALKING.md, "Exact contact").
  int max_contact_changes = 100;
  // Pushes, slope, a step and random terrain (sim/environment.hpp; the scenario's
  // `environment:` section): none, flat by default. Force pulses act in double
  // support too; impulses and the ground's shape in single support only.
  EnvironmentOptions environment{};
  // Stop token, read once per integration step: once true, the walk throws StopRequested (sim/closed_loop.hpp).
  const std::atomic<bool>* stop = nullptr;
  std::vector<std::string> problems(const std::string& prefix = "") const;
};

// After an impact the output y = q_{1..4} - h_d(tau) jumps to y0 with rate dy0;
// a high-gain law then demands a huge acceleration for a few ms and the stance
// foot would be pulled off the ground. The blend starts the step's reference at
// the post-impact state and returns it smoothly to the gait:
//     h_d(tau) + c(tau),   s = (tau - tau0) / w,
//     c = y0 H0(s) + w c1_0 H1(s) for s < 1, c = 0 for s >= 1,
// with c1_0 = dy0 / tau_dot0 and the quintic Hermite basis
//     H0 = 1 - 10 s^3 + 15 s^4 - 6 s^5,  H1 = s - 6 s^3 + 8 s^4 - 3 s^5
// (H0(0) = 1, H1'(0) = 1; every other value, first and second derivative at
// s = 0 and s = 1 is 0). So the blended output starts at y = 0, y_dot = 0, and
// c is C2 everywhere (continuous torque when the blend ends). c is a function of
// tau only, so the blended reference passes through OutputReference's
// (h_d, dh_d/dtau, d2h_d/dtau2) exactly and the input-output linearisation
// stays exact (test Walking.PostImpactBlendValuesAndDerivatives).
// The reference of a walking step before it is handed to the controller: the
// phase tau and what its derivatives need (tau_dot = grad_q . dq, tau_dd =
// grad_q . ddq + kappa), and h_d = q_d,1..4 with its tau-derivatives. For the
// clock gait tau = t / T, grad_q = 0, kappa = 0. walk_reference_sample() turns it
// into the GaitSample every controller receives.
struct OutputReference {
  double tau = 0.0, dtau = 0.0, kappa = 0.0;
  Vec5 grad_q = Vec5::Zero();
  Vec4 hd = Vec4::Zero(), hd1 = Vec4::Zero(), hd2 = Vec4::Zero();  // h_d, dh_d/dtau, d2h_d/dtau2
};

// The phase reference at a state: tau from the nominal model's hip position,
// h_d from the phase gait at tau (clamped to [-0.1, 1.1], tau itself is not).
OutputReference phase_reference(const Model& nominal, const PhaseGait& gait, const Vec5& q, const Vec5& dq);
// The Bezier reference at a state: tau = s = (c . q - theta_plus) / (theta_minus - theta_plus),
// kappa = 0, h_d from the polynomial at s (clamped to [-0.2, 1.2], s itself is not).
OutputReference bezier_reference(const BezierGait& gait, const Vec5& q, const Vec5& dq);
// What the controller receives for it (GaitSample's phase-indexed form).
GaitSample phase_indexed_sample(const OutputReference& r);
// A clock reference in walking: the gait's own sample at the time into the step,
// bit for bit what single support gives; past the period the end posture at rest.
GaitSample clock_walk_reference(const ClockGait& gait, double t_step);

struct PostImpactBlend {
  double tau0 = 0.0, width = 0.0;  // width 0: inactive
  Vec4 y0 = Vec4::Zero(), dy0_dtau = Vec4::Zero();
  // From the reference evaluated at the post-impact state (r.hd, r.hd1, r.tau,
  // r.dtau) and that state; inactive when width <= 0 or r.dtau <= 1e-6 (no phase rate).
  static PostImpactBlend start(const OutputReference& r, const Vec5& q, const Vec5& dq, double width);
  bool active(double tau) const { return width > 0.0 && tau < tau0 + width; }
  // c, dc/dtau, d2c/dtau2 at tau (zero when inactive).
  void at(double tau, Vec4& c, Vec4& c1, Vec4& c2) const;
  // Adds the correction to a reference evaluated at its own tau.
  void apply(OutputReference& r) const;
};

struct WalkSetup {
  const Model* nominal = nullptr;
  const TruePlant* plant = nullptr;
  const Controller* controller = nullptr;  // any controller of the single-support experiment
  ReferenceKind reference = ReferenceKind::Phase;
  const PhaseGait* phase = nullptr;    // for Phase
  const ClockGait* clock = nullptr;    // for Clock
  const BezierGait* bezier = nullptr;  // for Bezier
};

// Where the pinned-stance-foot assumption first broke.
struct ContactViolation {
  int step = -1;  // -1: none
  double t_s = 0.0;
  double tau = 0.0;
  double value = 0.0;  // F_y (N) for "normal_force", |F_x| / F_y for "friction_ratio"
  std::string which;   // "normal_force" (F_y < 0) or "friction_ratio" (|F_x| > mu F_y)
  bool any() const { return step >= 0; }
};

struct StepStats {
  int index = 0;
  double t_start_s = 0.0, duration_s = 0.0;
  double length_m = 0.0;        // landing foot x relative to the stance foot (true robot)
  double speed_mps = 0.0;       // length / duration
  Vec2 impulse = Vec2::Zero();  // N s
  double ke_before_J = 0.0, ke_after_J = 0.0;
  bool impact_valid = false;
  std::string impact_problem;
  double max_abs_y = 0.0;              // max |y| over the step (rad)
  double max_abs_y_late = 0.0;         // over tau > 0.25 (after the impact transient)
  double min_foot_before_mid_m = 0.0;  // lowest swing-foot height before mid-step
  bool scuffed = false;
  // Stance contact over the step's samples (every accepted RK4 step and the
  // touchdown instant, whatever record_every): the ground must push, F_y >= 0, and
  // |F_x| <= mu F_y. max_friction_ratio is over samples with F_y > 0.
  double min_normal_force_N = 0.0, max_normal_force_N = 0.0, max_friction_ratio = 0.0;
  double time_normal_violated_s = 0.0, time_friction_violated_s = 0.0;  // samples x dt
  bool contact_valid = true;
  ContactViolation first_violation;                    // first sample of the step outside the limits
  Vec5 q_plus = Vec5::Zero(), dq_plus = Vec5::Zero();  // after impact + relabel
  double x_stance_world_m = 0.0;
  double momentum_error = 0.0;  // |L+ - L-| about the impact point (should be ~1e-12)
  // Double support after this step's touchdown (gait.double_support_fraction > 0,
  // walk/double_support.hpp). The step is then its single support, the touchdown
  // that keeps the rear foot down, the double support and the rear foot's lift-off:
  // duration_s counts both phases, impulse is the front foot's, q_plus / dq_plus
  // are the state after the lift-off (relabelled), the next step's start.
  struct Foot {
    double min_normal_force_N = 0.0, max_friction_ratio = 0.0;  // over the phase's samples (ratio: F_y > 0)
  };
  bool double_support = false;       // the touchdown kept the rear foot down
  std::string touchdown_problem;     // why it could not (the swap impact of model/impact.hpp was used)
  Vec2 rear_impulse = Vec2::Zero();  // N s, the two-foot touchdown's rear-foot impulse
  double ds_duration_s = 0.0;
  Foot ds_rear, ds_front;     // both feet's contact over the double support
  std::string liftoff_cause;  // "scheduled" (the reference's end), "rear_force_zero" (the event) or
                              // "in_flight" (the rear foot was in a micro-flight at the phase's end)
  // Exact contact (model/two_foot_touchdown.hpp): a touchdown whose rear foot would
  // have to pull lifts it; it re-lands (a plastic impact), and a re-landing may in
  // turn lift the other foot. impulse and rear_impulse then sum every impact of the sequence.
  int micro_flights = 0;                   // flights of either foot after this touchdown
  double micro_flight_s = 0.0;             // their total duration
  double micro_flight_max_height_m = 0.0;  // the highest a flying foot rose (sampled, or the take-off's v^2 / 2|a|)
  // A foot that re-lands (or touches down) with no sticking impact slides on the ground
  // with Coulomb friction (model/sliding_foot.hpp) until it stops or lifts.
  int micro_slides = 0;
  double micro_slide_s = 0.0;       // their total duration
  double micro_slide_dist_m = 0.0;  // the total distance slid (sum of |dx| per slide)
  // Both feet's impulses of the touchdown's sequence push (F_y >= 0 each) inside the
  // friction cone (|F_x| <= mu F_y); a foot that carried none counts as pushing.
  bool impulses_push = true;
  double liftoff_rear_force_N = 0.0;     // the rear foot's normal force at the lift-off (>= 0: no pull)
  double liftoff_foot_accel_mps2 = 0.0;  // its vertical acceleration just after, in single support (>= 0: it leaves)
  bool liftoff_valid = true;
  // The single-support metrics of sim/metrics.hpp over the step's samples (the
  // accepted states and the touchdown instant): the tracking error e = y of
  // joints 1..4 against the reference the controller received, torque,
  // chattering, and the observer's corr(Upsilon_hat, Upsilon).
  RunMetrics tracking;
};

// One recorded sample (world coordinates: the ground is y = 0, x forward).
struct WalkRow {
  double t = 0.0;
  int step = 0;
  double tau = 0.0;
  Vec5 q, dq;
  Vec4 u, y;
  Vec2 grf;                       // the stance (in double support: the rear) foot's ground reaction
  Vec2 front_grf = Vec2::Zero();  // the front foot's in double support, zero in single support
  bool double_support = false;
  Vec2 stance_foot, stance_knee, hip, torso_top, swing_knee, swing_foot;
};

// ContactLost: with WalkOptions::stop_on_contact_violation, the stance foot's
// ground reaction left the limits (the pinned-foot model no longer holds).
// TimeLimit: max_time_s ran out before max_steps steps (not a completed walk).
enum class WalkStatus { Completed, Fell, InvalidImpact, Stalled, NonFinite, ContactLost, TimeLimit, Zeno };
const char* to_string(WalkStatus s);

// Contact verdict of a whole walk, from the per-step stats (the unfinished step included).
struct WalkContact {
  bool valid = true;
  double min_normal_force_N = 0.0, max_normal_force_N = 0.0, max_friction_ratio = 0.0;
  double time_normal_violated_s = 0.0, time_friction_violated_s = 0.0;
  ContactViolation first_violation;
  std::vector<int> steps_with_violation;
};

// Double support over a walk (the unfinished step included): how much of the
// time it took and both feet's contact in it.
struct WalkDoubleSupport {
  int steps = 0;                             // steps whose touchdown kept the rear foot down
  int swap_touchdowns = 0;                   // touchdowns where the rear foot had to lift at once
  double time_s = 0.0, time_fraction = 0.0;  // of the finished steps' time
  StepStats::Foot rear, front;
  bool transitions_valid = true;  // every two-foot touchdown and lift-off
  bool impulses_push = true;  // every two-foot touchdown's impulses pushed, inside the cone (StepStats::impulses_push)
  int micro_flights = 0;
  double micro_flight_s = 0.0, micro_flight_max_height_m = 0.0;
  int micro_slides = 0;
  double micro_slide_s = 0.0, micro_slide_dist_m = 0.0;
};

struct WalkResult {
  WalkStatus status = WalkStatus::Completed;
  std::string reason;
  double end_time_s = 0.0;
  std::vector<StepStats> steps;
  // The step in progress when the run ended (no touchdown; index, t_start and the
  // contact fields are set). Its samples count in contact().
  std::optional<StepStats> unfinished;
  std::vector<WalkRow> rows;
  int scuff_count = 0;
  RunMetrics tracking;  // the same metrics over every sample of the walk
  Vec5 q_final = Vec5::Zero(), dq_final = Vec5::Zero();
  bool ok() const { return status == WalkStatus::Completed; }
  double distance_m() const;
  double mean_speed_mps() const;  // distance / time of the completed steps
  WalkContact contact() const;
  WalkDoubleSupport double_support() const;
};

// Starting state on the reference at its start (tau = 0 / t = 0), with the
// ankle rate scaled from the reference so the robot moves forward.
void initial_state_for_walk(const WalkSetup& setup, double phase_rate_per_s, Vec5& q, Vec5& dq);

// A walk one step at a time (simulate_walk() runs it to the end). After the
// first step a step allocates nothing when the rows are reserved or recording
// is off (the per-step stats are reserved for max_steps; tests/test_no_alloc.cpp).
class Walker {
 public:
  // Throws std::invalid_argument for an incomplete setup or invalid options.
  Walker(const WalkSetup& setup, const Vec5& q0, const Vec5& dq0, const WalkOptions& opt);
  ~Walker();
  Walker(const Walker&) = delete;
  Walker& operator=(const Walker&) = delete;
  // Runs up to and including the next impact, or to the end of the walk.
  // False once the walk has ended (result().status says how).
  bool next_step();
  bool done() const;
  const WalkResult& result() const;
  WalkResult take();  // the result, moved out: the walker is spent
  void reserve_rows(std::size_t n);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

WalkResult simulate_walk(const WalkSetup& setup, const Vec5& q0, const Vec5& dq0, const WalkOptions& opt);

}  // namespace biped
