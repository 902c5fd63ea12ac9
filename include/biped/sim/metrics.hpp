#pragma once
// Per-controller metrics of a run (joints 1..4 unless stated), accumulated
// while the run goes: simulate() feeds a MetricsAccumulator the closed loop at
// every time of the grid t_k = k dt_s (RK4's steps; under cvode_bdf its dense
// output there, docs/MODEL.md §7), so the metrics do not depend on record_every
// and a run need not record anything to have them.
#include <cstddef>

#include "biped/model/defaults.hpp"
#include "biped/sim/metrics_core.hpp"
#include "biped/sim/trajectory.hpp"

namespace biped {

struct ContactLimits {
  double mu = defaults::kFriction;                                // Coulomb friction coefficient at the stance foot
  double swing_foot_tolerance_m = defaults::kSwingFootTolerance;  // allowed dip of the swing foot below ground
};

struct RunMetrics {
  Vec4 max_abs_error = Vec4::Zero();    // rad
  Vec4 rms_error = Vec4::Zero();        // rad
  Vec4 final_abs_error = Vec4::Zero();  // rad, at the last sample
  Vec4 max_abs_torque = Vec4::Zero();   // N m
  // RMS of the change of torque between consecutive samples of the grid (N m):
  // a chattering measure (zero for a smooth torque sampled finely).
  Vec4 chattering = Vec4::Zero();
  // Integral criteria over the run, summed over joints 1..4 (each sample weighted by
  // its interval, as the time_* metrics): ISE = int sum e^2 dt (rad^2 s), ITAE =
  // int t sum |e| dt (rad s^2), and the actuators' mechanical work int sum |u dq| dt (J).
  double ise = 0.0;
  double itae = 0.0;
  double energy_J = 0.0;
  double ankle_drift = 0.0;        // max |q0 - q0_d| (rad): what the unactuated joint did
  double final_ankle_drift = 0.0;  // |q0 - q0_d| at the end (rad)
  // Observer quality (meaningful for controllers with a WNN): Pearson
  // correlation of Upsilon_hat with the true Upsilon, and the fraction of
  // Upsilon it removes, 1 - sum (Upsilon - Upsilon_hat)^2 / sum Upsilon^2.
  Vec4 observer_correlation = Vec4::Zero();
  Vec4 observer_explained = Vec4::Zero();
  Vec4 max_abs_upsilon = Vec4::Zero();  // rad/s^2
  // Stance-foot contact (pinned-foot assumption, the rule of sim/contact.hpp):
  // the ground must push (F_y >= 0) and the force must stay in the friction
  // cone |F_x| <= mu F_y.
  double min_normal_force = 0.0;            // N
  double max_friction_ratio = 0.0;          // max |F_x| / F_y over samples with F_y > 0 (inf if F_y <= 0 occurs)
  double time_normal_violated = 0.0;        // s with F_y < 0
  double time_friction_violated = 0.0;      // s with F_y > 0 and |F_x| > mu F_y
  double first_contact_violation_t = -1.0;  // s, -1 when the contact held throughout
  bool contact_valid = true;
  double min_swing_foot_height = 0.0;  // m
  // The swing foot stayed above -swing_foot_tolerance_m (it did not go through the ground).
  bool swing_foot_clear = true;
  Vec4 time_saturated = Vec4::Zero();  // s spent at the torque limit, per joint
};

// The metrics of the samples added so far, in order (sim/metrics_core.hpp:
// each sample's time weight is the interval to the next one; the last one gets
// the interval before it, 0 when it is the only one). Fed the rows of a
// trajectory it gives exactly what compute_metrics() gives (it is what
// compute_metrics() runs). Never allocates.
class MetricsAccumulator {
 public:
  explicit MetricsAccumulator(const ContactLimits& contact = {}) : contact_(contact) {}
  void add(const Sample& s);
  std::size_t samples() const { return static_cast<std::size_t>(core_.n); }
  // undefined_metrics() when no sample was added.
  RunMetrics result() const;

 private:
  ContactLimits contact_;
  MetricsCore<double> core_;
};

// The metrics of what an accumulator took (undefined_metrics() when nothing):
// one robot's, or one lane's (lane_of, sim/metrics_core.hpp).
RunMetrics metrics_of(const MetricsCore<double>& m, const ContactLimits& contact);

// A run with no sample (it failed at t = 0) has no metrics: every value is NaN
// (null in JSON) and contact_valid is false, never a perfect-looking 0.
RunMetrics compute_metrics(const Trajectory& traj, const ContactLimits& contact = {});
RunMetrics undefined_metrics();

}  // namespace biped
