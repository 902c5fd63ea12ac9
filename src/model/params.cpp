#include "biped/model/params.hpp"

#include <cmath>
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
      out.push_back(fmt::format("{}link[{}].com_m: must lie in [0, length_m = {}], got {}", prefix, i, l.length_m, l.com_m));
  }
  if (!std::isfinite(gravity_mps2) || gravity_mps2 < 0.0)
    out.push_back(fmt::format("{}gravity_mps2: must be >= 0, got {}", prefix, gravity_mps2));
  return out;
}

}  // namespace biped
