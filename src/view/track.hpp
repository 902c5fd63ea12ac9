#pragma once
// One controller's run as the page animates and plots it (internal to
// src/view/): its name, status and headline metrics, then (filled by
// run_data.cpp / walk_data.cpp) t, the stick figure's points, the series.
#include <string>

#include "page_data.hpp"

namespace biped::view {

// The stick figure's points, in the order of run.csv's position columns.
inline constexpr const char* kPointNames[6] = {"stance_foot", "stance_knee", "hip",
                                               "torso_top",   "swing_knee",  "swing_foot"};

// name, kind, status, reason and "metrics": [[label, text, "ok"|"bad"|""], ...]
// from a summary entry (a single step's controllers.<name>, or a walk's summary.json).
Json track_header(const std::string& name, const Json& entry);

}  // namespace biped::view
