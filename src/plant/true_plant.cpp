#include "biped/plant/true_plant.hpp"
#include "biped/numerics/spd_solve.hpp"

#include <cmath>
#include <fmt/format.h>
#include <numbers>

namespace biped {
namespace {
UncertaintyLaw checked(const UncertaintyLaw& law) {
  const auto problems = law.problems("uncertainty.");
  if (!problems.empty()) {
    std::string msg = "invalid uncertainty law:";
    for (const auto& p : problems) msg += "\n  " + p;
    throw InvalidModel(msg);
  }
  return law;
}
}  // namespace

TruePlant::TruePlant(const ModelParams& nominal, const UncertaintyLaw& law)
    : nominal_(nominal), law_(checked(law)), constant_model_(law_.true_params(nominal, 0.0)) {
  // The torso mass at its extremes must stay a valid model too.
  if (law_.time_varying()) {
    (void)Model(law_.true_params(nominal, 0.25 * law_.torso_mass_period_s));
    (void)Model(law_.true_params(nominal, 0.75 * law_.torso_mass_period_s));
  }
  torso_mass_base_ = law_.true_params(nominal, 0.0).link[2].mass_kg;  // sin(0) = 0: the factor is 1
  // Every constant is affine in each mass with no inertia in the slope: the
  // constants of a robot whose only mass is a unit torso mass are the slope.
  ModelParams unit = constant_model_.params();
  for (auto& l : unit.link) {
    l.mass_kg = 0.0;
    l.inertia_kgm2 = 0.0;
  }
  unit.link[2].mass_kg = 1.0;
  unit.rotor = {};  // the rotors' J N^2 does not scale with the torso mass
  d_inertial_dm3_ = Model::inertial_of(unit);
}

Model::Inertial TruePlant::inertial_at(double t) const {
  if (!law_.time_varying()) return constant_model_.inertial();
  const double m3 = torso_mass_base_ *
                    (1.0 + law_.torso_mass_amplitude * std::sin(2.0 * std::numbers::pi * t / law_.torso_mass_period_s));
  return constant_model_.inertial().plus_scaled(d_inertial_dm3_, m3 - torso_mass_base_);
}

void TruePlant::relative_dynamics(const Trig& trig, const Vec5& dq, const Model::Inertial& k,
                                  RelativeDynamics& out) const {
  Dynamics d;
  Model::dynamics_with(k, gravity(), trig, to_absolute(dq), d);
  to_relative(d, out);
}

Model TruePlant::model_at(double t) const {
  return law_.time_varying() ? Model(law_.true_params(nominal_, t)) : constant_model_;
}

void TruePlant::relative_dynamics(const Trig& trig, const Vec5& dq, double t, RelativeDynamics& out) const {
  if (law_.time_varying()) {
    relative_dynamics(trig, dq, inertial_at(t), out);
  } else {
    Dynamics d;
    constant_model_.dynamics(trig, to_absolute(dq), d);
    to_relative(d, out);
  }
}

Vec5 TruePlant::acceleration(const Vec5& q, const Vec5& dq, const Vec5& tau_q, double t) const {
  RelativeDynamics r;
  relative_dynamics(Trig::of(to_absolute(q)), dq, t, r);
  return solve_spd(r.H, tau_q - disturbance(t) - r.B - r.G);
}

Vec5 TruePlant::uncertainty(const Model& nominal, const Vec5& q, const Vec5& dq, const Vec5& tau_q, double t) const {
  const RelativeDynamics n = biped::relative_dynamics(nominal, q, dq);
  const Vec5 nominal_acc = solve_spd(n.H, tau_q - n.B - n.G);
  return acceleration(q, dq, tau_q, t) - nominal_acc;
}

}  // namespace biped
