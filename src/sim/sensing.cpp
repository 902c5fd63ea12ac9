// Sensors and actuators between the true robot and the controller (sim/sensing.hpp).
#include "biped/sim/sensing.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numbers>

namespace biped {

namespace {
// The noise streams of a run's seed, one per signal.
enum Stream : std::uint64_t { kStreamQ = 1, kStreamDq = 2, kStreamTau = 3 };

// Steps of h in d when d is a whole multiple of h (to 1e-9 of a step), else -1.
long long whole_steps(double d, double h) {
  const double n = d / h;
  const double r = std::round(n);
  return std::abs(n - r) <= 1e-9 * std::max(1.0, r) ? static_cast<long long>(r) : -1;
}
}  // namespace

const char* to_string(VelocitySource v) { return v == VelocitySource::Measured ? "measured" : "difference"; }

bool SensingOptions::active() const { return !(*this == SensingOptions{}); }
bool ActuationOptions::active() const { return !(*this == ActuationOptions{}); }
bool ActuationOptions::friction() const {
  return (coulomb_Nm.array() != 0.0).any() || (viscous_Nms.array() != 0.0).any();
}

std::vector<std::string> sensing_problems(const SensingOptions& s, const ActuationOptions& a, double h, bool sampled,
                                          bool rk4, const char* section) {
  std::vector<std::string> out;
  if (std::isfinite(s.delay_s) && s.delay_s >= 0.0 && std::isfinite(h) && h > 0.0 && whole_steps(s.delay_s, h) < 0)
    out.push_back(fmt::format("sensing.delay_s: must be a whole multiple of the sample time {}.dt_s = {} s, got {}",
                              section, h, s.delay_s));
  ActuationOptions no_friction = a;
  no_friction.coulomb_Nm.setZero();
  no_friction.viscous_Nms.setZero();
  const bool needs_sampled = s.active() || no_friction.active();
  if (needs_sampled && !(sampled && rk4)) {
    const char* what = s.active() ? "sensing" : "actuation";
    out.push_back(
        fmt::format("{}: needs {}.mode: sampled with {}.integrator: rk4 (the controller reads its sensors "
                    "and commands its motors once per sample; friction alone works in any mode)",
                    what, section, section));
  }
  return out;
}

Vec5 friction_torque(const ActuationOptions& a, const Vec5& dq) {
  Vec5 f = Vec5::Zero();
  for (int l = 0; l < 4; ++l) {
    const double v = dq[l + 1];
    const double sign = static_cast<double>((v > 0.0) - (v < 0.0));
    f[l + 1] = -(a.coulomb_Nm[l] * sign + a.viscous_Nms[l] * v);
  }
  return f;
}

Sensors::Sensors(const SensingOptions& opt, double h, std::uint64_t seed)
    : o_(opt),
      h_(h),
      a_(std::isinf(opt.dq_cutoff_hz) ? 1.0 : -std::expm1(-2.0 * std::numbers::pi * opt.dq_cutoff_hz * h)),
      seed_(seed),
      q_rng_(seed, kStreamQ),
      dq_rng_(seed, kStreamDq) {
  const long long d = whole_steps(opt.delay_s, h);
  delay_ = d > 0 ? static_cast<std::size_t>(d) : 0;
  q_hist_.assign(delay_ + 1, Vec5::Zero());
  dq_hist_.assign(delay_ + 1, Vec5::Zero());
}

void Sensors::reset(const Vec5& q0, const Vec5& dq0) {
  head_ = 0;
  seen_ = 0;
  q_rng_ = numerics::StreamRng(seed_, kStreamQ);
  dq_rng_ = numerics::StreamRng(seed_, kStreamDq);
  for (auto& v : q_hist_) v = q0;  // before t = d the sensors report the initial state
  for (auto& v : dq_hist_) v = dq0;
  y_ = dq0;
}

void Sensors::measure(const Vec5& q, const Vec5& dq, Vec5& q_m, Vec5& dq_m) {
  // The delay line: slot head_ gets sample k; the oldest slot holds sample k - D.
  const std::size_t n = q_hist_.size();
  q_hist_[head_] = q;
  dq_hist_[head_] = dq;
  const std::size_t oldest = (head_ + 1) % n;
  head_ = oldest;
  const Vec5& qd = q_hist_[n == 1 ? 0 : oldest];
  const Vec5& dqd = dq_hist_[n == 1 ? 0 : oldest];
  for (int i = 0; i < 5; ++i) {
    double v = qd[i];
    if (o_.counts_per_rev[i] > 0.0) {
      const double delta = 2.0 * std::numbers::pi / o_.counts_per_rev[i];
      v = delta * std::round(v / delta);
    }
    if (o_.q_noise_std_rad[i] > 0.0) v += q_rng_.normal(0.0, o_.q_noise_std_rad[i]);
    q_m[i] = v;
  }
  if (o_.dq_source == VelocitySource::Measured) {
    dq_m = dqd;
  } else {
    // Differenced once two measured samples are the robot's: before, the initial state (dq0) stands.
    if (seen_ > delay_) y_ += a_ * ((q_m - q_prev_) / h_ - y_);
    dq_m = y_;
    q_prev_ = q_m;
  }
  for (int i = 0; i < 5; ++i)
    if (o_.dq_noise_std_radps[i] > 0.0) dq_m[i] += dq_rng_.normal(0.0, o_.dq_noise_std_radps[i]);
  ++seen_;
}

void Sensors::relabel(const Mat5& R) {
  for (auto& v : q_hist_) v = R * v;
  for (auto& v : dq_hist_) v = R * v;
  q_prev_ = R * q_prev_;
  y_ = R * y_;
}

Actuators::Actuators(const ActuationOptions& opt, double h, std::uint64_t seed)
    : o_(opt), h_(h), seed_(seed), rng_(seed, kStreamTau) {}

void Actuators::reset() {
  started_ = false;
  rng_ = numerics::StreamRng(seed_, kStreamTau);
}

void Actuators::command(const Vec5& u) {
  if (started_) tau_ = torque_at(h_);  // the motor's torque at the end of the last sample
  for (int l = 0; l < 4; ++l) {
    const int j = l + 1;
    double r = u[j];
    if (started_ && std::isfinite(o_.rate_limit_Nmps[l])) {
      const double step = o_.rate_limit_Nmps[l] * h_;
      r = std::clamp(r, rate_prev_[j] - step, rate_prev_[j] + step);
    }
    rate_prev_[j] = r;
    if (o_.torque_noise_std_Nm[l] > 0.0) r += rng_.normal(0.0, o_.torque_noise_std_Nm[l]);
    target_[j] = r;
  }
  if (!started_) tau_ = target_;  // the motor starts at its first command
  started_ = true;
}

void Actuators::relabel(const Mat5& P) {
  rate_prev_ = P * rate_prev_;
  target_ = P * target_;
  tau_ = P * tau_;
}

Vec5 Actuators::torque_at(double s) const {
  Vec5 t = Vec5::Zero();
  for (int l = 0; l < 4; ++l) {
    const int j = l + 1;
    const double T = o_.time_constant_s[l];
    t[j] = T > 0.0 ? target_[j] + (tau_[j] - target_[j]) * std::exp(-s / T) : target_[j];
  }
  return t;
}

}  // namespace biped
