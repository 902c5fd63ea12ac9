#include "biped/plant/true_plant.hpp"

#include <fmt/format.h>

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
}

Model TruePlant::model_at(double t) const {
  return law_.time_varying() ? Model(law_.true_params(nominal_, t)) : constant_model_;
}

void TruePlant::relative_dynamics(const Trig& trig, const Vec5& dq, double t, RelativeDynamics& out) const {
  Dynamics d;
  if (law_.time_varying()) {
    model_at(t).dynamics(trig, to_absolute(dq), d);
  } else {
    constant_model_.dynamics(trig, to_absolute(dq), d);
  }
  to_relative(d, out);
}

Vec5 TruePlant::acceleration(const Vec5& q, const Vec5& dq, const Vec5& tau_q, double t) const {
  RelativeDynamics r;
  relative_dynamics(Trig::of(to_absolute(q)), dq, t, r);
  return r.H.llt().solve(tau_q - disturbance(t) - r.B - r.G);
}

Vec5 TruePlant::uncertainty(const Model& nominal, const Vec5& q, const Vec5& dq, const Vec5& tau_q,
                            double t) const {
  const RelativeDynamics n = biped::relative_dynamics(nominal, q, dq);
  const Vec5 nominal_acc = n.H.llt().solve(tau_q - n.B - n.G);
  return acceleration(q, dq, tau_q, t) - nominal_acc;
}

}  // namespace biped
