#pragma once
// What a real robot's controller sees and what its motors deliver
// (docs/MODEL.md §7, "Sensing and actuation"): the sensors between the true
// state and the controller, the actuators between the controller's torque and
// the plant. All off by default (SensingOptions{}, ActuationOptions{}): the
// controller sees the exact state and the plant gets the saturated command, as
// the rest of the project assumes.
//
// Sensing, once per control sample t_k = k h (h = sim.dt_s, sampled mode):
//   q_m,k  = Q(q(t_k - d)) + n_q,k,   Q(x) = delta round(x / delta), delta = 2 pi / counts
//   dq_m,k = dq(t_k - d) + n_dq,k                                  (dq_source measured)
//   dq_m,k = y_k + n_dq,k,  y_k = y_{k-1} + a ((q_m,k - q_m,k-1) / h - y_{k-1}),
//            a = 1 - exp(-2 pi f_c h), y_0 = dq(0)                 (dq_source difference)
// with d = delay_s (a multiple of h; before t = d the sensors report the initial
// state, a differenced dq its dq(0) until the first difference of two of the
// robot's samples, at t = d + h), n_q and n_dq white Gaussian (std per joint, drawn once per sample) and
// f_c = dq_cutoff_hz (.inf: a = 1, the raw backward difference).
//
// Actuation: the command u_k (the controller's torque, saturated to
// sim.torque_limit) passes a rate limit |u_r,k - u_r,k-1| <= r h (u_r,0 = u_0),
// gets white torque noise n_tau,k, and drives a first-order motor
// T dtau/dt = u_r,k + n_tau,k - tau over the sample, solved exactly:
//   tau(t) = c_k + (tau_k - c_k) exp(-(t - t_k) / T),  c_k = u_r,k + n_tau,k,  tau_0 = c_0
// (T = 0: tau = c_k, held). Joint friction acts in the plant on the true joint
// velocity at every RK4 stage: tau_f,l = -(F_c,l sign(dq_l) + b_l dq_l), sign(0) = 0.
//
// Every noise value is drawn from a numerics::StreamRng stream of
// SimOptions::noise_seed, one stream per signal (q, dq, tau): a run's noise is a
// function of the seed alone, the same for every controller on the plant.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "biped/numerics/random.hpp"
#include "biped/numerics/types.hpp"

namespace biped {

enum class VelocitySource { Measured, Difference };
const char* to_string(VelocitySource v);

struct SensingOptions {
  Vec5 counts_per_rev = Vec5::Zero();      // encoder counts per revolution, q0..q4 (0: exact)
  Vec5 q_noise_std_rad = Vec5::Zero();     // white noise on q (rad, std)
  Vec5 dq_noise_std_radps = Vec5::Zero();  // white noise on dq (rad/s, std)
  VelocitySource dq_source = VelocitySource::Measured;
  double dq_cutoff_hz = std::numeric_limits<double>::infinity();  // difference: low-pass cut-off f_c
  double delay_s = 0.0;                                           // pure delay d
  bool active() const;                                            // anything but the exact state
  bool operator==(const SensingOptions&) const = default;
};

struct ActuationOptions {
  Vec4 rate_limit_Nmps = Vec4::Constant(std::numeric_limits<double>::infinity());  // |du/dt| <= r (N m/s)
  Vec4 time_constant_s = Vec4::Zero();      // first-order motor T (s); 0: ideal; cut-off 1 / (2 pi T)
  Vec4 coulomb_Nm = Vec4::Zero();           // Coulomb friction F_c (N m)
  Vec4 viscous_Nms = Vec4::Zero();          // viscous friction b (N m s/rad)
  Vec4 torque_noise_std_Nm = Vec4::Zero();  // white noise on the command (N m, std)
  bool active() const;                      // anything but the ideal actuator
  bool friction() const;                    // a friction term is set (the plant's, any mode)
  bool operator==(const ActuationOptions&) const = default;
};

// The problems of sensing and actuation for sample time h in mode `sampled`
// (every key but friction needs sampled mode and RK4), "sensing.KEY: ..." /
// "actuation.KEY: ..."; `section` names where the mode and the sample time are set.
std::vector<std::string> sensing_problems(const SensingOptions& s, const ActuationOptions& a, double h, bool sampled,
                                          bool rk4, const char* section = "sim");

// The joint friction torque on rows q1..q4 at the true velocity dq (row 0: 0).
Vec5 friction_torque(const ActuationOptions& a, const Vec5& dq);

// The sensors of one run: reset() at the initial state, then measure() once per
// sample, in order. The delay line holds the truth of the last D + 1 samples.
class Sensors {
 public:
  Sensors(const SensingOptions& opt, double h, std::uint64_t seed);
  void reset(const Vec5& q0, const Vec5& dq0);
  // The measured (q, dq) at sample k from the truth (q, dq) at sample k.
  void measure(const Vec5& q, const Vec5& dq, Vec5& q_m, Vec5& dq_m);
  // A walk's leg exchange between two samples (q+ = R q): the truth in the delay
  // line, the last measured q and the velocity filter move to the new labels; the
  // noise streams run on. Quantisation applies to the coordinates the controller reads.
  void relabel(const Mat5& R);
  std::size_t delay_samples() const { return delay_; }

 private:
  SensingOptions o_;
  double h_, a_;
  std::uint64_t seed_;
  std::size_t delay_ = 0, head_ = 0, seen_ = 0;
  std::vector<Vec5> q_hist_, dq_hist_;
  Vec5 q_prev_ = Vec5::Zero(), y_ = Vec5::Zero();
  numerics::StreamRng q_rng_, dq_rng_;
};

// The actuators of one run: reset() before the first sample, then command()
// once per sample (it first moves the motor's state to the last sample's end),
// torque_at() inside it.
class Actuators {
 public:
  Actuators(const ActuationOptions& opt, double h, std::uint64_t seed);
  void reset();
  // The sample's command u (rows q1..q4; row 0 ignored) through the rate limit and the noise.
  void command(const Vec5& u);
  // The motor torque at time s in [0, h] after the sample's start (rows q1..q4, row 0: 0).
  Vec5 torque_at(double s) const;
  // A walk's leg exchange (tau+ = P tau, P the joints' signed permutation, row 0 zero):
  // the motors' state moves to the new labels; the noise stream runs on.
  void relabel(const Mat5& P);

 private:
  ActuationOptions o_;
  double h_;
  std::uint64_t seed_;
  bool started_ = false;
  Vec5 rate_prev_ = Vec5::Zero(), target_ = Vec5::Zero(), tau_ = Vec5::Zero();
  numerics::StreamRng rng_;
};

}  // namespace biped
