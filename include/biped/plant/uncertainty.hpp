#pragma once
// The uncertainty the controller does not know (docs/MODEL.md §4): how the true robot
// differs from the nominal model. Every law is configurable; the defaults are the
// paper's experiment.
//
//  - constant factors on each link's mass and length (the COM distance d_i is
//    scaled with the length, so the COM stays at the same fraction of the link;
//    inertias are kept, both [decision]s, docs/MODEL.md §4);
//  - a time-varying torso mass m3(t) = m3 * f3 * (1 + a sin(2 pi t / P))
//    ([decision]: a = 0.2 and P = the step period); the dynamics use the
//    instantaneous mass, with no m-dot terms;
//  - an external disturbance torque in q coordinates, one sinusoid per row
//    tau_d,i(t) = A_i sin(w_i t + phi_i) (cos is phi = pi/2), on all five rows,
//    the unactuated one included.
#include <array>
#include <string>
#include <vector>

#include "biped/model/params.hpp"
#include "biped/model/types.hpp"

namespace biped {

struct Sinusoid {
  double amplitude = 0.0;    // N m
  double omega_radps = 0.0;  // rad/s
  double phase_rad = 0.0;    // rad
  double operator()(double t) const;
};

struct UncertaintyLaw {
  std::array<double, 5> mass_factor{1, 1, 1, 1, 1};
  std::array<double, 5> length_factor{1, 1, 1, 1, 1};
  double torso_mass_amplitude = 0.0;  // relative, e.g. 0.2 for +-20%
  double torso_mass_period_s = 0.6;
  std::array<Sinusoid, 5> disturbance{};  // rows q0..q4

  // The paper's experiment: m1, m2, m4, m5 doubled; torso mass +-20% over one
  // step period; all lengths +10%; tau_d = [0.4 sin 10t, 0.1 cos 10t,
  // 0.2 sin 10t, 0.2 cos 10t, 0.3 sin 10t].
  static UncertaintyLaw paper(double step_period_s = 0.6);
  // No uncertainty at all: the true plant is the nominal model.
  static UncertaintyLaw none();

  std::vector<std::string> problems(const std::string& prefix = "") const;

  // Link parameters of the true robot at time t.
  ModelParams true_params(const ModelParams& nominal, double t) const;
  Vec5 disturbance_torque(double t) const;
  bool time_varying() const { return torso_mass_amplitude != 0.0; }
};

}  // namespace biped
