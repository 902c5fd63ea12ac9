#pragma once
// The metrics accumulator written once over the scalar: `double` for one
// robot (MetricsAccumulator, sim/metrics.hpp, what simulate() feeds; metrics_of() its
// result) and a
// vector of lanes for several robots per step (src/sim/batch_lanes.inc), each
// lane doing the double instance's IEEE operations in the same order, so a
// lane's metrics are simulate()'s bit for bit (tests/test_batch.cpp).
//
// A sample's time weight (for ISE, ITAE, energy and the time_* metrics) is the
// interval to the next sample; the last one gets the interval before it (0
// when it is the only one): each sample's integrands wait in last_* until the
// next sample gives their interval. `live` says which lanes take the sample
// (a lane whose robot has ended keeps its sums); it is `true` for one robot.
#include <cmath>
#include <limits>

#include "biped/numerics/lanes.hpp"

namespace biped {

template <typename D>
struct MetricsCore {
  using M = lanes::Mask<D>;

  D max_abs_error[4], sum_e2[4], final_abs_error[4], max_abs_torque[4], sum_du2[4];
  D su[4], sh[4], suu[4], shh[4], suh[4], sres[4], max_abs_upsilon[4], time_saturated[4];
  D ise, itae, energy_J, ankle_drift, final_ankle_drift;
  D min_normal_force, max_friction_ratio, time_normal_violated, time_friction_violated;
  D first_contact_violation_t, min_swing_foot_height;
  // The last sample: what the next one (or the result) still needs of it.
  D last_tau[4], last_e2, last_te, last_power, last_t, last_dt;
  M last_normal_bad, last_friction_bad, last_saturated[4];
  D n;  // samples taken (an integer, exact in a double)

  BIPED_KERNEL MetricsCore() {
    const D zero = lanes::splat<D>(0.0), inf = lanes::splat<D>(std::numeric_limits<double>::infinity());
    for (int l = 0; l < 4; ++l) {
      max_abs_error[l] = sum_e2[l] = final_abs_error[l] = max_abs_torque[l] = sum_du2[l] = zero;
      su[l] = sh[l] = suu[l] = shh[l] = suh[l] = sres[l] = max_abs_upsilon[l] = time_saturated[l] = zero;
      last_tau[l] = zero;
      last_saturated[l] = zero < zero;
    }
    ise = itae = energy_J = ankle_drift = final_ankle_drift = zero;
    max_friction_ratio = time_normal_violated = time_friction_violated = zero;
    min_normal_force = min_swing_foot_height = inf;
    first_contact_violation_t = lanes::splat<D>(-1.0);
    last_e2 = last_te = last_power = last_t = last_dt = n = zero;
    last_normal_bad = last_friction_bad = zero < zero;
  }

  // The sample at time t: state (q, dq), reference qd, applied torque tau (rows
  // 1..4), true Upsilon (rows 1..4) and its estimate ups_hat, the ground
  // reaction (fx, fy), the swing foot's height, the joints at their torque
  // limit, and the friction coefficient of the contact rule (sim/contact.hpp).
  BIPED_KERNEL void add(M live, double t, const D* q, const double* qd, const D* dq, const D* tau, const D* upsilon,
                        const D* ups_hat, D fx, D fy, D swing_y, const M* saturated, double mu) {
    using lanes::select;
    // The previous sample's time-weighted terms, now that its interval is known.
    const M prev = live & (n > 0.0);
    last_dt = select(prev, t - last_t, last_dt);
    time_normal_violated = select(prev & last_normal_bad, time_normal_violated + last_dt, time_normal_violated);
    time_friction_violated = select(prev & last_friction_bad, time_friction_violated + last_dt, time_friction_violated);
    for (int l = 0; l < 4; ++l)
      time_saturated[l] = select(prev & last_saturated[l], time_saturated[l] + last_dt, time_saturated[l]);
    ise = select(prev, ise + last_e2 * last_dt, ise);
    itae = select(prev, itae + last_te * last_dt, itae);
    energy_J = select(prev, energy_J + last_power * last_dt, energy_J);

    D e2 = lanes::splat<D>(0.0), abs_e = e2, power = e2;
    for (int l = 0; l < 4; ++l) {
      const D e = q[l + 1] - qd[l + 1];
      e2 += e * e;
      abs_e += lanes::abs(e);
      power += lanes::abs(tau[l + 1] * dq[l + 1]);
      max_abs_error[l] = select(live, lanes::max(max_abs_error[l], lanes::abs(e)), max_abs_error[l]);
      sum_e2[l] = select(live, sum_e2[l] + e * e, sum_e2[l]);
      max_abs_torque[l] = select(live, lanes::max(max_abs_torque[l], lanes::abs(tau[l + 1])), max_abs_torque[l]);
      const D du = tau[l + 1] - last_tau[l];
      sum_du2[l] = select(prev, sum_du2[l] + du * du, sum_du2[l]);
      const D u = upsilon[l + 1], h = ups_hat[l];
      su[l] = select(live, su[l] + u, su[l]);
      sh[l] = select(live, sh[l] + h, sh[l]);
      suu[l] = select(live, suu[l] + u * u, suu[l]);
      shh[l] = select(live, shh[l] + h * h, shh[l]);
      suh[l] = select(live, suh[l] + u * h, suh[l]);
      sres[l] = select(live, sres[l] + (u - h) * (u - h), sres[l]);
      max_abs_upsilon[l] = select(live, lanes::max(max_abs_upsilon[l], lanes::abs(u)), max_abs_upsilon[l]);
      final_abs_error[l] = select(live, lanes::abs(e), final_abs_error[l]);
    }
    const D drift = lanes::abs(q[0] - qd[0]);
    ankle_drift = select(live, lanes::max(ankle_drift, drift), ankle_drift);
    final_ankle_drift = select(live, drift, final_ankle_drift);
    min_normal_force = select(live, lanes::min(min_normal_force, fy), min_normal_force);
    // friction_ratio and check_contact (sim/contact.cpp).
    const M pushes = fy > 0.0;
    const D ratio = lanes::abs(fx) / fy;
    const D friction = select(pushes, ratio, lanes::splat<D>(std::numeric_limits<double>::infinity()));
    max_friction_ratio = select(live, lanes::max(max_friction_ratio, friction), max_friction_ratio);
    const M normal_bad = fy < 0.0;
    const M friction_bad = pushes & (ratio > mu);
    first_contact_violation_t = select(live & (normal_bad | friction_bad) & (first_contact_violation_t < 0.0),
                                       lanes::splat<D>(t), first_contact_violation_t);
    min_swing_foot_height = select(live, lanes::min(min_swing_foot_height, swing_y), min_swing_foot_height);
    for (int l = 0; l < 4; ++l) {
      last_tau[l] = select(live, tau[l + 1], last_tau[l]);
      last_saturated[l] = select(live, saturated[l], last_saturated[l]);
    }
    last_t = select(live, lanes::splat<D>(t), last_t);
    last_e2 = select(live, e2, last_e2);
    last_te = select(live, t * abs_e, last_te);
    last_power = select(live, power, last_power);
    last_normal_bad = select(live, normal_bad, last_normal_bad);
    last_friction_bad = select(live, friction_bad, last_friction_bad);
    n = select(live, n + 1.0, n);
  }
};

// Lane l of a lane accumulator as one robot's.
template <typename D>
MetricsCore<double> lane_of(const MetricsCore<D>& m, int l) {
  MetricsCore<double> r;
  for (int j = 0; j < 4; ++j) {
    r.max_abs_error[j] = m.max_abs_error[j][l];
    r.sum_e2[j] = m.sum_e2[j][l];
    r.final_abs_error[j] = m.final_abs_error[j][l];
    r.max_abs_torque[j] = m.max_abs_torque[j][l];
    r.sum_du2[j] = m.sum_du2[j][l];
    r.su[j] = m.su[j][l];
    r.sh[j] = m.sh[j][l];
    r.suu[j] = m.suu[j][l];
    r.shh[j] = m.shh[j][l];
    r.suh[j] = m.suh[j][l];
    r.sres[j] = m.sres[j][l];
    r.max_abs_upsilon[j] = m.max_abs_upsilon[j][l];
    r.time_saturated[j] = m.time_saturated[j][l];
    r.last_tau[j] = m.last_tau[j][l];
    r.last_saturated[j] = m.last_saturated[j][l] != 0;
  }
  r.ise = m.ise[l];
  r.itae = m.itae[l];
  r.energy_J = m.energy_J[l];
  r.ankle_drift = m.ankle_drift[l];
  r.final_ankle_drift = m.final_ankle_drift[l];
  r.min_normal_force = m.min_normal_force[l];
  r.max_friction_ratio = m.max_friction_ratio[l];
  r.time_normal_violated = m.time_normal_violated[l];
  r.time_friction_violated = m.time_friction_violated[l];
  r.first_contact_violation_t = m.first_contact_violation_t[l];
  r.min_swing_foot_height = m.min_swing_foot_height[l];
  r.last_e2 = m.last_e2[l];
  r.last_te = m.last_te[l];
  r.last_power = m.last_power[l];
  r.last_t = m.last_t[l];
  r.last_dt = m.last_dt[l];
  r.last_normal_bad = m.last_normal_bad[l] != 0;
  r.last_friction_bad = m.last_friction_bad[l] != 0;
  r.n = m.n[l];
  return r;
}

}  // namespace biped
