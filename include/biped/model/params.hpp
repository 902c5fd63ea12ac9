#pragma once
// Link parameters of the planar 5-link biped (paper Table 1, docs/MODEL.md §1).
//
// Links, in chain order from the stance foot: 0 stance shank, 1 stance thigh,
// 2 torso, 3 swing thigh, 4 swing shank (the paper's links 1..5).
// `com_m` is the paper's d_i: the distance of the link's COM from its *lower*
// joint in upright posture (so for the swing links the COM lies l - d below
// the upper joint).
#include "biped/model/defaults.hpp"

#include <array>
#include <string>
#include <vector>

namespace biped {

struct LinkParams {
  double mass_kg = 0.0;
  double inertia_kgm2 = 0.0;  // about the COM, perpendicular to the plane
  double length_m = 0.0;
  double com_m = 0.0;  // the paper's d_i
  bool operator==(const LinkParams&) const = default;
};

struct ModelParams {
  std::array<LinkParams, 5> link{};
  double gravity_mps2 = defaults::kGravity;

  // Paper Table 1: torso 14.79 kg, thighs 5.28 kg, shanks 2.23 kg; I = 0.033 kg m^2.
  static ModelParams paper();
  // The planar 5-link RABBIT (Chevallereau et al., IEEE CSM 2003): torso 12 kg,
  // femurs 6.8 kg, tibias 3.2 kg, legs 0.8 m (params.cpp cites the table).
  static ModelParams rabbit();

  // Human-readable problems (empty when valid), each naming the field and value,
  // e.g. "link[2].mass_kg: must be > 0, got -1".
  std::vector<std::string> problems(const std::string& prefix = "") const;

  double total_mass() const;
  bool operator==(const ModelParams&) const = default;
};

// Human-readable link names, index 0..4.
const char* link_name(int i);

}  // namespace biped
