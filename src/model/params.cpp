#include "biped/model/params.hpp"

#include <cmath>
#include <stdexcept>
#include <fmt/format.h>

namespace biped {

ModelParams ModelParams::paper() {
  ModelParams p;
  const LinkParams shank{2.23, 0.033, 0.332, 0.189};
  const LinkParams thigh{5.28, 0.033, 0.302, 0.236};
  const LinkParams torso{14.79, 0.033, 0.486, 0.282};
  p.link = {shank, thigh, torso, thigh, shank};
  p.gravity_mps2 = defaults::kGravity;
  return p;
}

ModelParams ModelParams::rabbit() {
  // Chevallereau et al., "RABBIT: a testbed for advanced control theory", IEEE
  // Control Systems Magazine 23(5), 2003, Table 1: tibia 3.2 kg, 0.20 kg m^2,
  // 0.4 m, COM 0.128 m from the knee; femur 6.8 kg, 0.47 kg m^2, 0.4 m, COM
  // 0.163 m from the hip; torso 12 kg, 1.33 kg m^2, 0.625 m, COM 0.2 m above
  // the hip. d_i is measured from the link's lower joint (params.hpp), so the
  // shank's is 0.4 - 0.128 and the thigh's 0.4 - 0.163.
  ModelParams p;
  const LinkParams shank{3.2, 0.20, 0.4, 0.4 - 0.128};
  const LinkParams thigh{6.8, 0.47, 0.4, 0.4 - 0.163};
  const LinkParams torso{12.0, 1.33, 0.625, 0.2};
  p.link = {shank, thigh, torso, thigh, shank};
  p.gravity_mps2 = defaults::kGravity;
  return p;
}

ModelParams ModelParams::rabbit_book() {
  // Westervelt, Grizzle, Chevallereau, Choi & Morris, "Feedback Control of Dynamic
  // Bipedal Robot Locomotion", CRC 2007, as FROST encodes it: ayonga/frost-dev,
  // example/rabbit/urdf/five_link_walker.xacro (values "taken from" the book; added
  // in 5a49a95cc1447998525bc282ac3a6f6262e71c73, unchanged at e5dc0624d834520872bfa588dd3eda5643da71de):
  // MT 12, Mf 6.8, Mt 3.2 kg; IT 1.33, If 0.47, It 0.2 kg m^2; lT 0.63, lf 0.4,
  // lt 0.4 m; COMs pMT 0.24 above the hip, pMf 0.11 below the hip, pMt 0.24
  // below the knee. d_i from the lower joint (params.hpp): 0.4 - 0.24, 0.4 - 0.11.
  ModelParams p;
  const LinkParams shank{3.2, 0.2, 0.4, 0.4 - 0.24};
  const LinkParams thigh{6.8, 0.47, 0.4, 0.4 - 0.11};
  const LinkParams torso{12.0, 1.33, 0.63, 0.24};
  p.link = {shank, thigh, torso, thigh, shank};
  p.gravity_mps2 = defaults::kGravity;
  return p;
}

const std::vector<std::string>& ModelParams::preset_names() {
  static const std::vector<std::string> names = {"paper", "rabbit", "rabbit_book"};
  return names;
}

ModelParams ModelParams::preset(const std::string& name) {
  if (name == "paper") return paper();
  if (name == "rabbit") return rabbit();
  if (name == "rabbit_book") return rabbit_book();
  throw std::invalid_argument(fmt::format("model: must be paper, rabbit or rabbit_book, got '{}'", name));
}

double ModelParams::total_mass() const {
  double m = 0.0;
  for (const auto& l : link) m += l.mass_kg;
  return m;
}

const char* link_name(int i) {
  static const char* names[] = {"stance_shank", "stance_thigh", "torso", "swing_thigh", "swing_shank"};
  return (i >= 0 && i < 5) ? names[i] : "?";
}

std::vector<std::string> ModelParams::problems(const std::string& prefix) const {
  std::vector<std::string> out;
  // Names are formatted only for a problem: a valid model is checked without
  // allocating (walking builds the time-varying true robot at every impact).
  auto check_positive = [&](int i, const char* field, double v) {
    if (!std::isfinite(v) || !(v > 0.0))
      out.push_back(fmt::format("{}link[{}].{}: must be > 0, got {}", prefix, i, field, v));
  };
  for (int i = 0; i < 5; ++i) {
    const auto& l = link[i];
    check_positive(i, "mass_kg", l.mass_kg);
    check_positive(i, "inertia_kgm2", l.inertia_kgm2);
    check_positive(i, "length_m", l.length_m);
    if (!std::isfinite(l.com_m) || l.com_m < 0.0 || l.com_m > l.length_m)
      out.push_back(
          fmt::format("{}link[{}].com_m: must lie in [0, length_m = {}], got {}", prefix, i, l.length_m, l.com_m));
  }
  if (!std::isfinite(rotor.inertia_kgm2) || rotor.inertia_kgm2 < 0.0)
    out.push_back(fmt::format("{}rotor.inertia_kgm2: must be >= 0, got {}", prefix, rotor.inertia_kgm2));
  if (!std::isfinite(rotor.gear_ratio) || !(rotor.gear_ratio > 0.0))
    out.push_back(fmt::format("{}rotor.gear_ratio: must be > 0, got {}", prefix, rotor.gear_ratio));
  else if (std::isfinite(rotor.inertia_kgm2) && !std::isfinite(rotor.reflected_kgm2()))
    out.push_back(fmt::format("{}rotor: the reflected inertia J N^2 overflows, got inertia_kgm2 = {}, gear_ratio = {}",
                              prefix, rotor.inertia_kgm2, rotor.gear_ratio));
  if (!std::isfinite(gravity_mps2) || gravity_mps2 < 0.0)
    out.push_back(fmt::format("{}gravity_mps2: must be >= 0, got {}", prefix, gravity_mps2));
  return out;
}

}  // namespace biped
