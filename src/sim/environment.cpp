#include "biped/sim/environment.hpp"

#include <cmath>
#include <fmt/format.h>
#include <limits>

#include "biped/numerics/random.hpp"

namespace biped {

Vec2 Push::force() const { return magnitude_N * Vec2(std::cos(angle_rad), std::sin(angle_rad)); }
Vec2 Push::impulse() const { return impulse_Ns * Vec2(std::cos(angle_rad), std::sin(angle_rad)); }

bool EnvironmentOptions::active() const { return !pushes.empty() || ground_active(); }

bool EnvironmentOptions::ground_active() const {
  return slope_rad != 0.0 || step_height_m != 0.0 || terrain_height_std_m != 0.0;
}

std::vector<std::string> environment_problems(const EnvironmentOptions& e, bool walking) {
  std::vector<std::string> out;
  if (e.pushes.size() > static_cast<std::size_t>(kMaxPushes))
    out.push_back(fmt::format("environment.pushes: at most {} pushes, got {}", kMaxPushes, e.pushes.size()));
  for (std::size_t i = 0; i < e.pushes.size(); ++i) {
    const Push& p = e.pushes[i];
    const std::string at = fmt::format("environment.pushes[{}].", i);
    if (!(std::isfinite(p.magnitude_N) && p.magnitude_N >= 0.0))
      out.push_back(fmt::format("{}magnitude_N: must be a finite number >= 0, got {}", at, p.magnitude_N));
    if (!std::isfinite(p.angle_rad)) out.push_back(fmt::format("{}angle_rad: must be finite, got {}", at, p.angle_rad));
    if (!(std::isfinite(p.start_s) && p.start_s >= 0.0))
      out.push_back(fmt::format("{}start_s: must be a finite number >= 0, got {}", at, p.start_s));
    if (!(std::isfinite(p.duration_s) && p.duration_s > 0.0))
      out.push_back(
          fmt::format("{}duration_s: must be > 0 (a pulse; impulse_Ns for an impulse), got {}", at, p.duration_s));
    if (!(std::isfinite(p.impulse_Ns) && p.impulse_Ns >= 0.0))
      out.push_back(fmt::format("{}impulse_Ns: must be a finite number >= 0, got {}", at, p.impulse_Ns));
    else if (p.impulse_Ns > 0.0 && p.magnitude_N != 0.0)
      out.push_back(
          fmt::format("{}impulse_Ns: an impulse has no magnitude_N (a pulse or an impulse), got "
                      "magnitude_N = {}",
                      at, p.magnitude_N));
    if (!walking && (p.step >= 0 || p.phase >= 0.0))
      out.push_back(fmt::format("{}step: walking only (single support: start_s is the time)", at));
    if (walking && p.phase >= 0.0 && p.step < 0)
      out.push_back(
          fmt::format("{}phase: needs step (the step whose phase starts the push), got step = {}", at, p.step));
  }
  if (!walking && e.ground_active())
    out.push_back("environment: slope_rad, step and terrain are walking's (a single step has no touchdown)");
  if (!(std::isfinite(e.slope_rad) && std::abs(e.slope_rad) <= 0.3))
    out.push_back(fmt::format("environment.slope_rad: must lie in [-0.3, 0.3], got {}", e.slope_rad));
  if (!(std::isfinite(e.step_height_m) && std::abs(e.step_height_m) <= 0.2))
    out.push_back(fmt::format("environment.step.height_m: must lie in [-0.2, 0.2], got {}", e.step_height_m));
  if (e.step_height_m != 0.0 && !(std::isfinite(e.step_at_m) && e.step_at_m > 0.0))
    out.push_back(
        fmt::format("environment.step.at_m: must be > 0 (ahead of the first stance foot), got {}", e.step_at_m));
  if (!(std::isfinite(e.terrain_height_std_m) && e.terrain_height_std_m >= 0.0 && e.terrain_height_std_m <= 0.1))
    out.push_back(
        fmt::format("environment.terrain.height_std_m: must lie in [0, 0.1], got {}", e.terrain_height_std_m));
  return out;
}

PushSchedule::PushSchedule(const std::vector<Push>& pushes)
    : pushes_(pushes), starts_(pushes.size()), delivered_(pushes.size(), 0) {
  for (std::size_t i = 0; i < pushes_.size(); ++i) {
    starts_[i] = pushes_[i].step < 0 ? pushes_[i].start_s : std::numeric_limits<double>::quiet_NaN();
    has_impulses_ = has_impulses_ || pushes_[i].is_impulse();
  }
}

Vec2 PushSchedule::force_over(double t, double h) const {
  Vec2 f = Vec2::Zero();
  const double mid = t + 0.5 * h;
  for (std::size_t i = 0; i < pushes_.size(); ++i)
    if (!pushes_[i].is_impulse() && mid >= starts_[i] && mid < starts_[i] + pushes_[i].duration_s)
      f += pushes_[i].force();
  return f;
}

Vec2 PushSchedule::take_impulses(double t, double h) {
  Vec2 p = Vec2::Zero();
  for (std::size_t i = 0; i < pushes_.size(); ++i)
    if (pushes_[i].is_impulse() && !delivered_[i] && starts_[i] < t + 0.5 * h) {
      p += pushes_[i].impulse();
      delivered_[i] = 1;
    }
  return p;
}

void PushSchedule::start_step(int step, double t_step) {
  for (std::size_t i = 0; i < pushes_.size(); ++i)
    if (pushes_[i].step == step && pushes_[i].phase < 0.0) starts_[i] = t_step + pushes_[i].start_s;
}

void PushSchedule::at_phase(int step, double phase, double t_next) {
  for (std::size_t i = 0; i < pushes_.size(); ++i)
    if (pushes_[i].step == step && pushes_[i].phase >= 0.0 && std::isnan(starts_[i]) && phase >= pushes_[i].phase)
      starts_[i] = t_next;
}

double terrain_height(const EnvironmentOptions& e, int foothold) {
  if (foothold <= 0 || e.terrain_height_std_m == 0.0) return 0.0;
  // One stream per foothold: r_j does not depend on how many steps came before.
  numerics::StreamRng rng(e.terrain_seed, static_cast<std::uint64_t>(foothold));
  return rng.normal(0.0, e.terrain_height_std_m);
}

double ground_world_y(const EnvironmentOptions& e, int foothold, double world_x) {
  const double step = e.step_height_m != 0.0 && world_x >= e.step_at_m ? e.step_height_m : 0.0;
  return world_x * std::tan(e.slope_rad) + step + terrain_height(e, foothold);
}

Vec2 to_ground_frame(double slope_rad, const Vec2& f) {
  const double c = std::cos(slope_rad), s = std::sin(slope_rad);
  return Vec2(c * f[0] + s * f[1], -s * f[0] + c * f[1]);  // onto t = (c, s) and n = (-s, c)
}

void grade_on_slope(ImpactResult& r, double slope_rad) {
  r.impulse = to_ground_frame(slope_rad, r.impulse);
  r.normal_ok = r.impulse[1] > 0.0;
  r.friction_ok = r.normal_ok && std::abs(r.impulse[0]) <= r.mu * r.impulse[1];
  r.liftoff_ok = to_ground_frame(slope_rad, r.base_velocity_plus)[1] > 0.0;
}

}  // namespace biped
