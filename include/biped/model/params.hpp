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

// The motors of the four actuated joints (stance knee, stance hip, swing hip,
// swing knee), all alike: rotor inertia J and gear ratio N add the reflected
// inertia J N^2 on each relative joint, 1/2 J N^2 dq_j^2 of kinetic energy
// (docs/MODEL.md §2, "Rotor inertia"). J = 0 (the default) is the rigid-link model.
struct RotorParams {
  double inertia_kgm2 = 0.0;  // J, about the rotor's axis
  double gear_ratio = 1.0;    // N: motor turns per joint turn
  // J N^2 (+0.0 when J is zero, of either sign).
  double reflected_kgm2() const { return inertia_kgm2 * gear_ratio * gear_ratio + 0.0; }
  bool operator==(const RotorParams&) const = default;
};

struct ModelParams {
  std::array<LinkParams, 5> link{};
  double gravity_mps2 = defaults::kGravity;
  RotorParams rotor{};

  // Paper Table 1: torso 14.79 kg, thighs 5.28 kg, shanks 2.23 kg; I = 0.033 kg m^2.
  static ModelParams paper();
  // The planar 5-link RABBIT (Chevallereau et al., IEEE CSM 2003): torso 12 kg,
  // femurs 6.8 kg, tibias 3.2 kg, legs 0.8 m (params.cpp cites the table).
  static ModelParams rabbit();
  // RABBIT as Westervelt et al. (CRC 2007) and FROST's five_link_walker give it:
  // the 2003 masses, inertias and leg lengths, other COMs, a 0.63 m torso
  // (params.cpp cites the files).
  static ModelParams rabbit_book();
  // The presets by the name a file gives them (`model: rabbit`), in presets()'
  // order; preset() throws std::invalid_argument naming the choices.
  static const std::vector<std::string>& preset_names();
  static ModelParams preset(const std::string& name);

  // Human-readable problems (empty when valid), each naming the field and value,
  // e.g. "link[2].mass_kg: must be > 0, got -1".
  std::vector<std::string> problems(const std::string& prefix = "") const;

  double total_mass() const;
  bool operator==(const ModelParams&) const = default;
};

// A robot preset: the one table (params.cpp) that names, builds and cites each,
// which the loaders, `biped model --model`, Python and the schema's text read.
struct ModelPreset {
  const char* name;  // as a file gives it: `model: rabbit`
  ModelParams (*make)();
  const char* source;  // where its numbers come from, in a few words
};
const std::vector<ModelPreset>& model_presets();
// "a (source a), b (source b) or c (source c)" or, quoted, "`a`, `b`, `c`".
std::string model_preset_list(bool with_sources);

// Human-readable link names, index 0..4.
const char* link_name(int i);

}  // namespace biped
