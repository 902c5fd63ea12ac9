#include "biped/campaign/metric_set.hpp"

#include <fmt/format.h>

namespace biped::campaign {

namespace {
MetricSet make(MetricSetKind kind, std::vector<MetricInfo> metrics) {
  MetricSet s{kind, std::move(metrics), {}};
  for (const auto& m : s.metrics) s.names.push_back(m.name);
  return s;
}
}  // namespace

const MetricSet& metric_set(MetricSetKind kind) {
  // Single support: the columns of Table 2, the torque they cost, how much it
  // chatters and the actuators' work (docs/MONTE_CARLO.md).
  static const MetricSet single = [] {
    std::vector<MetricInfo> m;
    for (int j = 0; j < 4; ++j) m.push_back({fmt::format("max_abs_error[{}]", j), "rad", true});
    for (int j = 0; j < 4; ++j) m.push_back({fmt::format("rms_error[{}]", j), "rad", true});
    for (int j = 0; j < 4; ++j) m.push_back({fmt::format("max_abs_torque[{}]", j), "N m", false});
    m.push_back({"ankle_drift", "rad", true});
    for (int j = 0; j < 4; ++j) m.push_back({fmt::format("chattering[{}]", j), "N m", true});
    m.push_back({"energy_J", "J", false});
    return make(MetricSetKind::SingleStep, std::move(m));
  }();
  // Walking: how far and how fast, what the stance contact needed, and the tracking
  // error over the walk, worst joint (docs/WALKING.md).
  static const MetricSet walking = make(MetricSetKind::Walking, {{"steps", "steps", false},
                                                                 {"distance_m", "m", false},
                                                                 {"mean_speed_mps", "m/s", false},
                                                                 {"min_normal_force_N", "N", false},
                                                                 {"max_friction_ratio", "|F_x| / F_y", true},
                                                                 {"max_abs_y_late_rad", "rad", true},
                                                                 {"max_energy_lost_J", "J", false},
                                                                 {"max_abs_error_rad", "rad", true},
                                                                 {"rms_error_rad", "rad", true}});
  return kind == MetricSetKind::Walking ? walking : single;
}

const MetricSet* metric_set_starting_with(const std::string& name) {
  for (const MetricSetKind k : {MetricSetKind::SingleStep, MetricSetKind::Walking})
    if (metric_set(k).names.front() == name) return &metric_set(k);
  return nullptr;
}

std::string figure_stem(const std::string& metric_name) {
  std::string stem = metric_name;
  for (auto& ch : stem)
    if (ch == '[' || ch == ']') ch = '_';
  while (!stem.empty() && stem.back() == '_') stem.pop_back();
  return stem;
}

}  // namespace biped::campaign
