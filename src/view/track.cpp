#include "track.hpp"

#include <fmt/format.h>

#include <initializer_list>

namespace biped::view {

namespace {

const Json* at(const Json& j, std::initializer_list<const char*> path) {
  const Json* p = &j;
  for (const char* k : path) {
    if (!p->is_object() || !p->contains(k)) return nullptr;
    p = &(*p)[k];
  }
  return p;
}

std::string num_text(const Json& v, const char* unit) {
  if (v.is_number()) return fmt::format("{:.4g}{}", v.get<double>(), unit);
  if (v.is_array()) {
    std::string s;
    for (const auto& x : v) {
      if (!s.empty()) s += ' ';
      s += x.is_number() ? fmt::format("{:.3g}", x.get<double>()) : std::string("-");
    }
    return s + unit;
  }
  return "-";
}

// A row of the metrics table when the entry holds the value.
void add(Json& rows, const Json& entry, std::initializer_list<const char*> path, const char* label,
         const char* unit = "") {
  if (const Json* v = at(entry, path); v && !v->is_null()) rows.push_back(Json::array({label, num_text(*v, unit), ""}));
}
void add_flag(Json& rows, const Json& entry, std::initializer_list<const char*> path, const char* label,
              const char* yes, const char* no) {
  if (const Json* v = at(entry, path); v && v->is_boolean())
    rows.push_back(Json::array({label, v->get<bool>() ? yes : no, v->get<bool>() ? "ok" : "bad"}));
}

}  // namespace

Json track_header(const std::string& name, const Json& entry) {
  Json tr;
  tr["name"] = name;
  tr["kind"] = str_at(entry, "kind", str_at(entry, "controller", "?"));
  tr["status"] = str_at(entry, "status", "?");
  tr["reason"] = str_at(entry, "reason");
  Json m = Json::array();
  m.push_back(Json::array({"status", tr["status"], tr["status"] == "completed" ? "ok" : "bad"}));
  if (at(entry, {"tracking"})) {  // a walk's summary.json
    add(m, entry, {"steps"}, "steps");
    add(m, entry, {"distance_m"}, "distance", " m");
    add(m, entry, {"mean_speed_mps"}, "mean speed", " m/s");
    add_flag(m, entry, {"impacts", "all_valid"}, "impacts", "all valid", "NOT all valid");
    add_flag(m, entry, {"contact", "contact_valid"}, "stance contact", "valid", "VIOLATED");
    add(m, entry, {"contact", "min_normal_force_N"}, "min F_y", " N");
    add(m, entry, {"contact", "max_friction_ratio"}, "max |F_x|/F_y");
    add(m, entry, {"tracking", "max_abs_error"}, "max |e| (walk)", " rad");
    add(m, entry, {"last_steps", "max_abs_error"}, "max |e| (last steps)", " rad");
    add(m, entry, {"last_steps", "mean_observer_correlation"}, "mean corr (last steps)");
    add(m, entry, {"double_support", "time_fraction"}, "double support (time)");
  } else {
    add(m, entry, {"end_time_s"}, "end time", " s");
    add(m, entry, {"max_abs_error"}, "max |e|", " rad");
    add(m, entry, {"rms_error"}, "RMS e", " rad");
    add(m, entry, {"max_abs_torque"}, "max |u|", " N m");
    add(m, entry, {"chattering"}, "chattering", " N m");
    add_flag(m, entry, {"contact", "valid"}, "stance contact", "valid", "VIOLATED");
    add(m, entry, {"contact", "min_normal_force_N"}, "min F_y", " N");
    add(m, entry, {"contact", "max_friction_ratio"}, "max |F_x|/F_y");
    add_flag(m, entry, {"swing_foot_clear"}, "swing foot", "clear", "below ground");
    add(m, entry, {"observer_correlation"}, "corr(Y^, Y)");
  }
  tr["metrics"] = m;
  return tr;
}

}  // namespace biped::view
