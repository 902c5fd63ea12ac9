#include "biped/sim/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "biped/sim/contact.hpp"

namespace biped {

RunMetrics undefined_metrics() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  RunMetrics m;
  for (Vec4* v : {&m.max_abs_error, &m.rms_error, &m.final_abs_error, &m.max_abs_torque, &m.chattering,
                  &m.observer_correlation, &m.observer_explained, &m.max_abs_upsilon, &m.time_saturated})
    v->setConstant(nan);
  m.ankle_drift = m.final_ankle_drift = nan;
  m.ise = m.itae = m.energy_J = nan;
  m.min_normal_force = m.max_friction_ratio = m.time_normal_violated = m.time_friction_violated = nan;
  m.first_contact_violation_t = nan;
  m.min_swing_foot_height = nan;
  m.contact_valid = false;
  m.swing_foot_clear = false;
  return m;
}

void MetricsAccumulator::add(const Sample& s) {
  const bool saturated[4] = {(s.saturated & 1u) != 0, (s.saturated & 2u) != 0, (s.saturated & 4u) != 0,
                             (s.saturated & 8u) != 0};
  core_.add(true, s.t, s.q.data(), s.qd.data(), s.dq.data(), s.tau_q.data(), s.upsilon.data(), s.upsilon_hat.data(),
            s.grf[0], s.grf[1], s.swing_foot[1], saturated, contact_.mu);
}

RunMetrics MetricsAccumulator::result() const { return metrics_of(core_, contact_); }

RunMetrics metrics_of(const MetricsCore<double>& c, const ContactLimits& contact) {
  if (c.n == 0.0) return undefined_metrics();
  RunMetrics m;
  // The last sample's time-weighted terms, with the interval before it.
  const double tail = c.n > 1.0 ? c.last_dt : 0.0;
  m.time_normal_violated = c.time_normal_violated + (c.last_normal_bad ? tail : 0.0);
  m.time_friction_violated = c.time_friction_violated + (c.last_friction_bad ? tail : 0.0);
  m.ise = c.ise + c.last_e2 * tail;
  m.itae = c.itae + c.last_te * tail;
  m.energy_J = c.energy_J + c.last_power * tail;
  const double n = c.n;
  for (int l = 0; l < 4; ++l) {
    m.time_saturated[l] = c.time_saturated[l] + (c.last_saturated[l] ? tail : 0.0);
    m.max_abs_error[l] = c.max_abs_error[l];
    m.final_abs_error[l] = c.final_abs_error[l];
    m.max_abs_torque[l] = c.max_abs_torque[l];
    m.max_abs_upsilon[l] = c.max_abs_upsilon[l];
    m.rms_error[l] = std::sqrt(c.sum_e2[l] / n);
    m.chattering[l] = c.n > 1.0 ? std::sqrt(c.sum_du2[l] / (n - 1.0)) : 0.0;
    const double cov = c.suh[l] / n - c.su[l] * c.sh[l] / (n * n);
    const double vu = c.suu[l] / n - c.su[l] * c.su[l] / (n * n);
    const double vh = c.shh[l] / n - c.sh[l] * c.sh[l] / (n * n);
    m.observer_correlation[l] = (vu > 0.0 && vh > 0.0) ? cov / std::sqrt(vu * vh) : 0.0;
    m.observer_explained[l] = c.suu[l] > 0.0 ? 1.0 - c.sres[l] / c.suu[l] : 0.0;
  }
  m.ankle_drift = c.ankle_drift;
  m.final_ankle_drift = c.final_ankle_drift;
  m.min_normal_force = c.min_normal_force;
  m.max_friction_ratio = c.max_friction_ratio;
  m.first_contact_violation_t = c.first_contact_violation_t;
  m.contact_valid = c.first_contact_violation_t < 0.0;
  m.min_swing_foot_height = c.min_swing_foot_height;
  m.swing_foot_clear = c.min_swing_foot_height >= -contact.swing_foot_tolerance_m;
  return m;
}

RunMetrics compute_metrics(const Trajectory& traj, const ContactLimits& contact) {
  MetricsAccumulator acc(contact);
  for (const Sample& s : traj.samples) acc.add(s);
  return acc.result();
}

}  // namespace biped
