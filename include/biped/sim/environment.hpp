#pragma once
// What the world does to the robot (docs/MODEL.md §7, "Environment"): pushes on
// the torso and, for walking, the ground's slope and height. All off by default
// (EnvironmentOptions{}): nothing pushes and the ground is the flat line y = 0.
//
// A push is a force pulse F = magnitude (cos angle, sin angle) at the true
// torso's centre of mass p_T(theta), applied in the plant only (the controllers
// do not know it) as the generalised force J_T(theta)^T F of the pinned-foot
// model: H theta_dd + B + G = T^T (tau - d) + J_T^T F. It acts on the steps
// [t_k, t_k + h) whose midpoint lies in [start, start + duration): held over
// each RK4 step, so a pulse on the grid delivers exactly F x duration. The
// stance foot's ground reaction then carries -F (linear momentum balance).
// An impulse P = impulse (cos angle, sin angle) (N s) is the pulse's limit: at the
// sample nearest its start the true rates jump by H^-1 J_T^T P, exactly (the
// pinned foot's impulsive reaction does no work in theta); the ground's
// impulse M dv_com - P is not checked against the contact rule.
//
// Walking ground, in world coordinates (the first stance foot at the origin):
// foothold j (j = 0 the first stance foot, step k lands on foothold k + 1) lies on
//   Y_j(X) = X tan(alpha) + step_height [X >= step_at] + r_j,
// alpha the slope (positive uphill, +x), r_j the random height of foothold j.
// In step k the swing foot touches down when it reaches Y_{k+1} past mid-step;
// before mid-step its scuffs are measured against Y_{k-1}, the ground it left,
// up to halfway to the stance foot and against Y_k from there (no risers: an
// edge is not an obstacle to a point foot). The first swing foot's foothold is
// the level patch the initial state puts it on.
#include <cstdint>
#include <string>
#include <vector>

#include "biped/model/impact.hpp"
#include "biped/numerics/types.hpp"

namespace biped {

struct Push {
  double magnitude_N = 0.0;  // |F|
  double angle_rad = 0.0;    // direction from +x (forward) towards +y (up)
  double start_s = 0.0;      // plant time; with step >= 0, time since that step's start
  double duration_s = 0.1;   // > 0 (a pulse)
  double impulse_Ns = 0.0;   // > 0: an impulse of this size instead (magnitude_N 0, duration_s unused)
  int step = -1;             // walking: the step it happens in (-1: start_s is plant time)
  double phase = -1.0;  // walking, with step: starts at the first sample after the phase reaches this (< 0: start_s)
  Vec2 force() const;
  Vec2 impulse() const;
  bool is_impulse() const { return impulse_Ns > 0.0; }
  bool operator==(const Push&) const = default;
};

inline constexpr int kMaxPushes = 16;

struct EnvironmentOptions {
  std::vector<Push> pushes;
  double slope_rad = 0.0;             // walking: ground slope, positive uphill
  double step_at_m = 0.0;             // walking: world x of a step's edge (from the first stance foot)
  double step_height_m = 0.0;         // walking: its height (0: no step)
  double terrain_height_std_m = 0.0;  // walking: std of the random height of each landing spot
  std::uint64_t terrain_seed = 1;     // its stream (a campaign sample derives its own)
  bool active() const;                // anything but today's flat, quiet world
  bool ground_active() const;         // the walking ground differs from y = 0
  bool operator==(const EnvironmentOptions&) const = default;
};

// The problems of the options, each "environment.KEY: ..." (walking: the walk's keys are allowed).
std::vector<std::string> environment_problems(const EnvironmentOptions& e, bool walking);

// The resolved pulses of a run: plant-time starts (NaN until a walk resolves a step's push).
class PushSchedule {
 public:
  PushSchedule() = default;
  explicit PushSchedule(const std::vector<Push>& pushes);
  bool empty() const { return pushes_.empty(); }
  // The summed force over the step [t, t + h) (its midpoint's pulses).
  Vec2 force_over(double t, double h) const;
  // The impulses whose start is nearest the sample t (start < t + h / 2) not yet
  // delivered, summed; each is delivered once.
  Vec2 take_impulses(double t, double h);
  bool has_impulses() const { return has_impulses_; }
  // Walking: resolves the pushes of step `step` whose start is a time into it (t_step: the step's plant start).
  void start_step(int step, double t_step);
  // Walking: resolves the phase-triggered pushes of `step` once the phase reached theirs (start: t_next).
  void at_phase(int step, double phase, double t_next);

 private:
  std::vector<Push> pushes_;
  std::vector<double> starts_;
  std::vector<char> delivered_;
  bool has_impulses_ = false;
};

// r_j: the random height of foothold j (its own stream of terrain_seed); 0 for j <= 0 (the first feet).
double terrain_height(const EnvironmentOptions& e, int foothold);
// The ground's world height under foothold j at world x: x tan(alpha) + step_height [x >= step_at] + r_j.
double ground_world_y(const EnvironmentOptions& e, int foothold, double world_x);
// A force in the ground's frame: (tangential, along the slope uphill; normal, out of the ground).
Vec2 to_ground_frame(double slope_rad, const Vec2& f);

// The landing impact's validity on a slope: its impulse in the ground's frame
// (to_ground_frame), the ground pushing along the normal, the cone about it and
// the old stance foot leaving along it. The map itself does not change: the
// plastic point-foot impact stops the landing foot in both directions
// (E2 = [J_foot, I2], model/impact.hpp), whatever the ground's orientation.
void grade_on_slope(ImpactResult& r, double slope_rad);

}  // namespace biped
