#include "biped/plant/uncertainty.hpp"
#include "biped/numerics/fast_math.hpp"

#include <cmath>
#include <numbers>
#include <fmt/format.h>

namespace biped {

double Sinusoid::operator()(double t) const { return amplitude * std::sin(omega_radps * t + phase_rad); }

UncertaintyLaw UncertaintyLaw::paper(double step_period_s) {
  UncertaintyLaw u;
  u.mass_factor = {2.0, 2.0, 1.0, 2.0, 2.0};
  u.length_factor = {1.1, 1.1, 1.1, 1.1, 1.1};
  u.torso_mass_amplitude = 0.2;
  u.torso_mass_period_s = step_period_s;
  const double c = std::numbers::pi / 2.0;  // cos x = sin(x + pi/2)
  u.disturbance = {Sinusoid{0.4, 10.0, 0.0}, Sinusoid{0.1, 10.0, c}, Sinusoid{0.2, 10.0, 0.0}, Sinusoid{0.2, 10.0, c},
                   Sinusoid{0.3, 10.0, 0.0}};
  return u;
}

UncertaintyLaw UncertaintyLaw::none() { return UncertaintyLaw{}; }

std::vector<std::string> UncertaintyLaw::problems(const std::string& prefix) const {
  std::vector<std::string> out;
  for (int i = 0; i < 5; ++i) {
    if (!std::isfinite(mass_factor[i]) || !(mass_factor[i] > 0.0))
      out.push_back(fmt::format("{}mass_factor[{}]: must be > 0, got {}", prefix, i, mass_factor[i]));
    if (!std::isfinite(length_factor[i]) || !(length_factor[i] > 0.0))
      out.push_back(fmt::format("{}length_factor[{}]: must be > 0, got {}", prefix, i, length_factor[i]));
    const auto& d = disturbance[i];
    if (!std::isfinite(d.amplitude) || !std::isfinite(d.omega_radps) || !std::isfinite(d.phase_rad))
      out.push_back(fmt::format("{}disturbance[{}]: must be finite, got amplitude {}, omega {}, phase {}", prefix, i,
                                d.amplitude, d.omega_radps, d.phase_rad));
  }
  if (!std::isfinite(torso_mass_amplitude) || torso_mass_amplitude <= -1.0 || torso_mass_amplitude >= 1.0)
    out.push_back(fmt::format("{}torso_mass_amplitude: must lie in (-1, 1) so the mass stays positive, got {}", prefix,
                              torso_mass_amplitude));
  if (!std::isfinite(torso_mass_period_s) || !(torso_mass_period_s > 0.0))
    out.push_back(fmt::format("{}torso_mass_period_s: must be > 0, got {}", prefix, torso_mass_period_s));
  return out;
}

ModelParams UncertaintyLaw::true_params(const ModelParams& nominal, double t) const {
  ModelParams p = nominal;
  for (int i = 0; i < 5; ++i) {
    p.link[i].mass_kg *= mass_factor[i];
    p.link[i].length_m *= length_factor[i];
    p.link[i].com_m *= length_factor[i];
  }
  if (torso_mass_amplitude != 0.0)
    p.link[2].mass_kg *= 1.0 + torso_mass_amplitude * std::sin(2.0 * std::numbers::pi * t / torso_mass_period_s);
  return p;
}

Vec5 UncertaintyLaw::disturbance_torque(double t) const {
  double arg[5], sn[5], cs[5];
  for (int i = 0; i < 5; ++i) arg[i] = disturbance[i].omega_radps * t + disturbance[i].phase_rad;
  sincos_in_place(arg, sn, cs, 5);  // the five sines in one vectorised pass
  Vec5 d;
  for (int i = 0; i < 5; ++i) d[i] = disturbance[i].amplitude * sn[i];
  return d;
}

}  // namespace biped
