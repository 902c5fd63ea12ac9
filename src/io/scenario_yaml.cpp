// Scenario files (YAML) <-> Scenario; the format is documented key by key in
// docs/SCENARIO.md. Loading never stops at the first problem: every reader
// records "path: message, got value" and carries on with the default, so a
// user sees everything that is wrong with a file at once.
#include "biped/io/scenario_yaml.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>

namespace biped::io {

namespace {

// Bounds that keep a scenario runnable in memory and time (and the loader
// itself bounded: the gait check samples every millisecond of the period).
constexpr double kMaxPeriodS = 60.0;
constexpr double kMaxSteps = 1e7;
constexpr double kMaxRecordedSamples = 1e6;
constexpr int kMaxSubsteps = 1000;
constexpr std::size_t kMaxOverrideSegments = 32;
constexpr std::size_t kMaxListAppend = 64;

const char* const kLinkNames[5] = {"stance_shank", "stance_thigh", "torso", "swing_thigh", "swing_shank"};

std::string join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }
std::string index(const std::string& path, std::size_t i) { return fmt::format("{}[{}]", path, i); }

// A short, printable rendering of a scalar for messages.
std::string quote_short(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (out.size() >= 60) {
      out += "...";
      break;
    }
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) out += fmt::format("\\x{:02x}", u);
    else out += c;
  }
  return "'" + out + "'";
}

// What a node is, for "got ..." (never the whole subtree: it may be huge or cyclic).
std::string describe(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Undefined: return "nothing";
    case YAML::NodeType::Null: return "null";
    case YAML::NodeType::Scalar: return (n.Tag() == "!" ? "string " : "") + quote_short(n.Scalar());
    case YAML::NodeType::Sequence: return fmt::format("a list of {} item{}", n.size(), n.size() == 1 ? "" : "s");
    case YAML::NodeType::Map: return fmt::format("a map of {} key{}", n.size(), n.size() == 1 ? "" : "s");
  }
  return "?";
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                                                     std::tolower(static_cast<unsigned char>(b[j - 1]))
                                                 ? 0
                                                 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string suggestion(const std::string& got, const std::vector<std::string>& known) {
  if (got.size() > 200) return "";
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const auto& k : known) {
    const std::size_t d = edit_distance(got, k);
    if (d < best_d) best_d = d, best = k;
  }
  const std::size_t allowed = std::max<std::size_t>(2, best.size() / 3);
  if (best.empty() || best_d > allowed) return "";
  return fmt::format(" (did you mean '{}'?)", best);
}

std::string list_of(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s;
}

// ---------------------------------------------------------------------------
// Scalar parsing (YAML 1.2 core schema, strictly: a quoted "1.0" is a string).

bool parse_number(const std::string& s, double& out) {
  std::string t = s;
  bool neg = false;
  if (!t.empty() && (t[0] == '+' || t[0] == '-')) {
    neg = t[0] == '-';
    t.erase(0, 1);
  }
  if (t == ".inf" || t == ".Inf" || t == ".INF") {
    out = neg ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
    return true;
  }
  if (s == ".nan" || s == ".NaN" || s == ".NAN") {
    out = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  // [0-9]+ ( . [0-9]* )? | . [0-9]+, then ( [eE] [-+]? [0-9]+ )?
  std::size_t i = 0, digits = 0;
  while (i < t.size() && std::isdigit(static_cast<unsigned char>(t[i]))) ++i, ++digits;
  if (i < t.size() && t[i] == '.') {
    ++i;
    while (i < t.size() && std::isdigit(static_cast<unsigned char>(t[i]))) ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    ++i;
    if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
    std::size_t ed = 0;
    while (i < t.size() && std::isdigit(static_cast<unsigned char>(t[i]))) ++i, ++ed;
    if (ed == 0) return false;
  }
  if (i != t.size()) return false;
  double v = 0.0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (r.ec == std::errc::result_out_of_range) {
    // Overflow: report as out of range rather than silently becoming inf; underflow is 0.
    double probe = 0.0;
    std::istringstream is(t);
    is >> probe;
    if (std::abs(probe) > 1.0 || std::isinf(probe)) return false;
    v = 0.0;
  } else if (r.ec != std::errc() || r.ptr != t.data() + t.size()) {
    return false;
  }
  out = neg ? -v : v;
  return true;
}

bool parse_integer(const std::string& s, long long& out) {
  if (s.empty()) return false;
  const char* b = s.data();
  const char* e = s.data() + s.size();
  if (*b == '+') ++b;
  if (b == e) return false;
  const auto r = std::from_chars(b, e, out);
  return r.ec == std::errc() && r.ptr == e;
}

bool parse_u64(const std::string& s, std::uint64_t& out) {
  if (s.empty()) return false;
  const char* b = s.data();
  const char* e = s.data() + s.size();
  if (*b == '+') ++b;
  if (b == e || *b == '-') return false;
  const auto r = std::from_chars(b, e, out);
  return r.ec == std::errc() && r.ptr == e;
}

bool is_plain_scalar(const YAML::Node& n) { return n.IsScalar() && n.Tag() != "!"; }

// ---------------------------------------------------------------------------

struct Ctx {
  std::vector<std::string> problems;
  void add(const std::string& path, const std::string& msg) { problems.push_back(path + ": " + msg); }
};

// Reads one YAML map: keys must be strings, unique and known.
class MapReader {
 public:
  MapReader(Ctx& ctx, const YAML::Node& node, std::string path, std::vector<std::string> known)
      : ctx_(ctx), path_(std::move(path)), known_(std::move(known)) {
    if (!node.IsMap()) {
      ctx_.add(path_.empty() ? "<top level>" : path_, "must be a map, got " + describe(node));
      ok_ = false;
      return;
    }
    for (auto it = node.begin(); it != node.end(); ++it) {
      const YAML::Node k = it->first;
      if (!k.IsScalar()) {
        ctx_.add(path_.empty() ? "<top level>" : path_, "keys must be plain names, got " + describe(k));
        continue;
      }
      const std::string key = k.Scalar();
      if (entries_.count(key)) {
        ctx_.add(join(path_, key), "duplicate key");
        continue;
      }
      entries_.emplace(key, it->second);
      order_.push_back(key);
    }
  }
  bool ok() const { return ok_; }
  const std::string& path() const { return path_; }
  std::string sub(const std::string& key) const { return join(path_, key); }

  // The value of `key` if present (key must be one of the known keys).
  std::optional<YAML::Node> get(const std::string& key) const {
    const auto it = entries_.find(key);
    if (it == entries_.end()) return std::nullopt;
    return it->second;
  }
  bool has(const std::string& key) const { return entries_.count(key) != 0; }

  // Reports every key that is not known. `hint` adds to the message of specific keys.
  void finish(const std::map<std::string, std::string>& hint = {}) const {
    for (const auto& key : order_) {
      if (std::find(known_.begin(), known_.end(), key) != known_.end()) continue;
      const auto h = hint.find(key);
      if (h != hint.end()) {
        ctx_.add(sub(key), h->second);
        continue;
      }
      ctx_.add(sub(key), fmt::format("unknown key{}; known keys here: {}", suggestion(key, known_), list_of(known_)));
    }
  }

 private:
  Ctx& ctx_;
  std::string path_;
  std::vector<std::string> known_;
  std::map<std::string, YAML::Node> entries_;
  std::vector<std::string> order_;
  bool ok_ = true;
};

bool read_double(Ctx& ctx, const YAML::Node& n, const std::string& path, double& out) {
  double v = 0.0;
  if (!is_plain_scalar(n) || !parse_number(n.Scalar(), v)) {
    std::string extra;
    if (n.IsScalar() && n.Tag() == "!" && parse_number(n.Scalar(), v)) extra = " (remove the quotes)";
    else if (n.IsScalar() && (n.Scalar() == "inf" || n.Scalar() == "-inf" || n.Scalar() == "infinity"))
      extra = " (write infinity as .inf)";
    ctx.add(path, "must be a number, got " + describe(n) + extra);
    return false;
  }
  out = v;
  return true;
}

bool read_finite(Ctx& ctx, const YAML::Node& n, const std::string& path, double& out) {
  double v = 0.0;
  if (!read_double(ctx, n, path, v)) return false;
  if (!std::isfinite(v)) {
    ctx.add(path, "must be a finite number, got " + describe(n));
    return false;
  }
  out = v;
  return true;
}

bool read_int(Ctx& ctx, const YAML::Node& n, const std::string& path, int& out) {
  long long v = 0;
  if (!is_plain_scalar(n) || !parse_integer(n.Scalar(), v)) {
    ctx.add(path, "must be an integer, got " + describe(n));
    return false;
  }
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
    ctx.add(path, "integer out of range, got " + describe(n));
    return false;
  }
  out = static_cast<int>(v);
  return true;
}

bool read_u64(Ctx& ctx, const YAML::Node& n, const std::string& path, std::uint64_t& out) {
  std::uint64_t v = 0;
  if (!is_plain_scalar(n) || !parse_u64(n.Scalar(), v)) {
    ctx.add(path, "must be an integer in 0..18446744073709551615, got " + describe(n));
    return false;
  }
  out = v;
  return true;
}

bool read_bool(Ctx& ctx, const YAML::Node& n, const std::string& path, bool& out) {
  if (is_plain_scalar(n)) {
    const std::string& s = n.Scalar();
    if (s == "true" || s == "True" || s == "TRUE") return out = true, true;
    if (s == "false" || s == "False" || s == "FALSE") return out = false, true;
  }
  ctx.add(path, "must be true or false, got " + describe(n));
  return false;
}

bool read_string(Ctx& ctx, const YAML::Node& n, const std::string& path, std::string& out) {
  if (!n.IsScalar()) {
    ctx.add(path, "must be a string, got " + describe(n));
    return false;
  }
  out = n.Scalar();
  return true;
}

// A name that is also a file or directory name: letters, digits, '_', '-', '.'.
bool valid_file_name(const std::string& s) {
  if (s.empty() || s.size() > 100 || s == "." || s == ".." || s[0] == '.') return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
}

bool read_name(Ctx& ctx, const YAML::Node& n, const std::string& path, std::string& out) {
  std::string s;
  if (!read_string(ctx, n, path, s)) return false;
  if (!valid_file_name(s)) {
    ctx.add(path, "must be 1..100 letters, digits, '_', '-' or '.' (not starting with '.'; it names files), got " +
                      quote_short(s));
    return false;
  }
  out = s;
  return true;
}

// Exactly N numbers. `allow_scalar`: one number stands for all N.
template <typename Setter>
void read_numbers(Ctx& ctx, const YAML::Node& n, const std::string& path, std::size_t count, bool allow_scalar,
                  Setter set) {
  if (allow_scalar && n.IsScalar()) {
    double v = 0.0;
    if (read_double(ctx, n, path, v))
      for (std::size_t i = 0; i < count; ++i) set(i, v);
    return;
  }
  if (!n.IsSequence() || n.size() != count) {
    ctx.add(path, fmt::format("must be a list of {} numbers{}, got {}", count, allow_scalar ? " (or one number)" : "",
                              describe(n)));
    return;
  }
  for (std::size_t i = 0; i < count; ++i) {
    double v = 0.0;
    if (read_double(ctx, n[i], index(path, i), v)) set(i, v);
  }
}

void read_vec5(Ctx& ctx, const YAML::Node& n, const std::string& path, Vec5& out) {
  read_numbers(ctx, n, path, 5, false, [&](std::size_t i, double v) { out[static_cast<int>(i)] = v; });
}
void read_vec4(Ctx& ctx, const YAML::Node& n, const std::string& path, Vec4& out, bool allow_scalar = true) {
  read_numbers(ctx, n, path, 4, allow_scalar, [&](std::size_t i, double v) { out[static_cast<int>(i)] = v; });
}
void read_array5(Ctx& ctx, const YAML::Node& n, const std::string& path, std::array<double, 5>& out) {
  read_numbers(ctx, n, path, 5, false, [&](std::size_t i, double v) { out[i] = v; });
}

// Helpers binding a MapReader key to a field.
void opt_double(Ctx& ctx, const MapReader& r, const std::string& key, double& out) {
  if (auto n = r.get(key)) read_double(ctx, *n, r.sub(key), out);
}
void opt_int(Ctx& ctx, const MapReader& r, const std::string& key, int& out) {
  if (auto n = r.get(key)) read_int(ctx, *n, r.sub(key), out);
}
void opt_bool(Ctx& ctx, const MapReader& r, const std::string& key, bool& out) {
  if (auto n = r.get(key)) read_bool(ctx, *n, r.sub(key), out);
}
void opt_vec4(Ctx& ctx, const MapReader& r, const std::string& key, Vec4& out) {
  if (auto n = r.get(key)) read_vec4(ctx, *n, r.sub(key), out);
}

void add_prefixed(Ctx& ctx, const std::vector<std::string>& problems) {
  ctx.problems.insert(ctx.problems.end(), problems.begin(), problems.end());
}

// "invalid gait:\n  gait.x: ..." or "invalid gait: the stance leg ..." -> "gait: ..." lines.
void add_exception_lines(Ctx& ctx, const std::string& what, const std::string& header, const std::string& path) {
  std::vector<std::string> lines;
  std::istringstream is(what);
  std::string line;
  while (std::getline(is, line)) {
    const auto b = line.find_first_not_of(' ');
    if (b != std::string::npos) lines.push_back(line.substr(b));
  }
  for (auto& l : lines) {
    if (l == header + ":") continue;
    if (l.rfind(header + ": ", 0) == 0) l = l.substr(header.size() + 2);
    if (l.rfind(path + ".", 0) == 0 || l.rfind(path + ":", 0) == 0) ctx.problems.push_back(l);
    else ctx.problems.push_back(path + ": " + l);
  }
}

// ---------------------------------------------------------------------------
// Sections.

const std::vector<std::string> kLinkKeys{"mass_kg", "inertia_kgm2", "length_m", "com_m"};

void read_link(Ctx& ctx, const YAML::Node& n, const std::string& path, LinkParams& l) {
  MapReader r(ctx, n, path, kLinkKeys);
  if (!r.ok()) return;
  opt_double(ctx, r, "mass_kg", l.mass_kg);
  opt_double(ctx, r, "inertia_kgm2", l.inertia_kgm2);
  opt_double(ctx, r, "length_m", l.length_m);
  opt_double(ctx, r, "com_m", l.com_m);
  r.finish();
}

void read_model(Ctx& ctx, const YAML::Node& n, ModelParams& m) {
  MapReader r(ctx, n, "model", {"links", "gravity_mps2"});
  std::array<std::string, 5> link_path;
  for (int i = 0; i < 5; ++i) link_path[i] = index("model.links", static_cast<std::size_t>(i));
  if (r.ok()) {
    opt_double(ctx, r, "gravity_mps2", m.gravity_mps2);
    if (auto links = r.get("links")) {
      if (links->IsSequence()) {
        if (links->size() != 5) {
          ctx.add("model.links", "must be a list of 5 links (stance_shank, stance_thigh, torso, swing_thigh, "
                                 "swing_shank) or a map by link name, got " + describe(*links));
        } else {
          for (std::size_t i = 0; i < 5; ++i) read_link(ctx, (*links)[i], link_path[i], m.link[i]);
        }
      } else if (links->IsMap()) {
        std::vector<std::string> names(std::begin(kLinkNames), std::end(kLinkNames));
        MapReader lr(ctx, *links, "model.links", names);
        if (lr.ok()) {
          for (int i = 0; i < 5; ++i) {
            link_path[i] = join("model.links", kLinkNames[i]);
            if (auto l = lr.get(kLinkNames[i])) read_link(ctx, *l, link_path[i], m.link[i]);
          }
          lr.finish();
        }
      } else {
        ctx.add("model.links", "must be a list of 5 links or a map by link name, got " + describe(*links));
      }
    }
    r.finish();
  }
  // Range checks of the struct, with its "link[i]" renamed to the YAML path.
  for (auto p : m.problems("")) {
    if (p.rfind("link[", 0) == 0 && p.size() > 7 && p[6] == ']') {
      const int i = p[5] - '0';
      if (i >= 0 && i < 5) p = link_path[i] + p.substr(7);
      ctx.problems.push_back(p);
    } else {
      ctx.problems.push_back("model." + p);
    }
  }
}

void read_disturbance(Ctx& ctx, const YAML::Node& n, const std::string& path, std::array<Sinusoid, 5>& d) {
  if (n.IsScalar() && n.Scalar() == "none") {
    d = {};
    return;
  }
  if (!n.IsSequence() || n.size() != 5) {
    ctx.add(path, "must be a list of 5 {amplitude, omega_radps, phase_rad} (rows q0..q4) or 'none', got " +
                      describe(n));
    return;
  }
  for (std::size_t i = 0; i < 5; ++i) {
    MapReader r(ctx, n[i], index(path, i), {"amplitude", "omega_radps", "phase_rad"});
    if (!r.ok()) continue;
    opt_double(ctx, r, "amplitude", d[i].amplitude);
    opt_double(ctx, r, "omega_radps", d[i].omega_radps);
    opt_double(ctx, r, "phase_rad", d[i].phase_rad);
    r.finish();
  }
}

void read_uncertainty(Ctx& ctx, const YAML::Node& n, double period_s, UncertaintyLaw& u) {
  u = UncertaintyLaw::paper(period_s);
  if (n.IsScalar() && (n.Scalar() == "none" || n.Scalar() == "paper")) {
    if (n.Scalar() == "none") u = UncertaintyLaw::none();
    return;
  }
  MapReader r(ctx, n, "uncertainty",
              {"base", "mass_factor", "length_factor", "torso_mass_amplitude", "torso_mass_period_s", "disturbance"});
  if (!r.ok()) {
    ctx.problems.back() += " (or 'none' or 'paper')";
    return;
  }
  if (auto b = r.get("base")) {
    if (b->IsScalar() && b->Scalar() == "none") u = UncertaintyLaw::none();
    else if (!(b->IsScalar() && b->Scalar() == "paper"))
      ctx.add("uncertainty.base", "must be 'paper' or 'none', got " + describe(*b));
  }
  if (auto v = r.get("mass_factor")) read_array5(ctx, *v, "uncertainty.mass_factor", u.mass_factor);
  if (auto v = r.get("length_factor")) read_array5(ctx, *v, "uncertainty.length_factor", u.length_factor);
  opt_double(ctx, r, "torso_mass_amplitude", u.torso_mass_amplitude);
  opt_double(ctx, r, "torso_mass_period_s", u.torso_mass_period_s);
  if (auto v = r.get("disturbance")) read_disturbance(ctx, *v, "uncertainty.disturbance", u.disturbance);
  r.finish();
}

void read_gait(Ctx& ctx, const YAML::Node& n, GaitParams& g) {
  MapReader r(ctx, n, "gait",
              {"step_length_m", "period_s", "hip_height_m", "clearance_m", "torso_angle_rad", "pendulum_length_m"});
  if (!r.ok()) return;
  opt_double(ctx, r, "step_length_m", g.step_length_m);
  opt_double(ctx, r, "period_s", g.period_s);
  opt_double(ctx, r, "hip_height_m", g.hip_height_m);
  opt_double(ctx, r, "clearance_m", g.clearance_m);
  opt_double(ctx, r, "torso_angle_rad", g.torso_angle_rad);
  opt_double(ctx, r, "pendulum_length_m", g.pendulum_length_m);
  r.finish();
}

void read_initial(Ctx& ctx, const YAML::Node& n, Vec5& q, Vec5& dq) {
  MapReader r(ctx, n, "initial", {"q_offset", "dq_offset"});
  if (!r.ok()) return;
  if (auto v = r.get("q_offset")) read_vec5(ctx, *v, "initial.q_offset", q);
  if (auto v = r.get("dq_offset")) read_vec5(ctx, *v, "initial.dq_offset", dq);
  r.finish();
}

void read_sim(Ctx& ctx, const YAML::Node& n, SimOptions& s) {
  MapReader r(ctx, n, "sim",
              {"mode", "dt_s", "duration_s", "substeps", "record_every", "min_hip_height_m", "joint_limits",
               "torque_limit", "contact", "stop_on_contact_violation"});
  if (!r.ok()) return;
  if (auto v = r.get("mode")) {
    if (!v->IsScalar() || !sim_mode_from_string(v->Scalar(), s.mode))
      ctx.add("sim.mode", "must be 'continuous' or 'sampled', got " + describe(*v) +
                              (v->IsScalar() ? suggestion(v->Scalar(), {"continuous", "sampled"}) : ""));
  }
  opt_double(ctx, r, "dt_s", s.dt_s);
  opt_double(ctx, r, "duration_s", s.duration_s);
  opt_int(ctx, r, "substeps", s.substeps);
  opt_int(ctx, r, "record_every", s.record_every);
  if (auto v = r.get("min_hip_height_m")) read_finite(ctx, *v, "sim.min_hip_height_m", s.min_hip_height_m);
  if (auto v = r.get("joint_limits")) {
    MapReader jl(ctx, *v, "sim.joint_limits", {"lower", "upper"});
    if (jl.ok()) {
      if (auto x = jl.get("lower")) read_vec5(ctx, *x, "sim.joint_limits.lower", s.limits.lower);
      if (auto x = jl.get("upper")) read_vec5(ctx, *x, "sim.joint_limits.upper", s.limits.upper);
      jl.finish();
    }
  }
  opt_vec4(ctx, r, "torque_limit", s.torque_limit);
  if (auto v = r.get("contact")) {
    MapReader c(ctx, *v, "sim.contact", {"mu"});
    if (c.ok()) {
      opt_double(ctx, c, "mu", s.contact.mu);
      c.finish();
    }
  }
  opt_bool(ctx, r, "stop_on_contact_violation", s.stop_on_contact_violation);
  r.finish();
}

const std::vector<std::string> kSmcKeys{"lambda1",  "lambda2",  "k",     "phi",       "observer", "compensator",
                                        "lambda_c", "lambda_e", "sigma", "dead_zone", "wnn"};
const std::vector<std::string> kCtcKeys{"kp", "kd"};

void read_wnn(Ctx& ctx, const YAML::Node& n, const std::string& path, WnnParams& w) {
  MapReader r(ctx, n, path,
              {"inputs", "input_scale", "nodes", "centre_min", "centre_max", "dilation_min", "dilation_max", "seed",
               "grid_inputs"});
  if (!r.ok()) return;
  std::vector<std::string> names;
  for (const auto& x : {WnnInput::Error, WnnInput::ErrorRate, WnnInput::Position, WnnInput::Velocity,
                        WnnInput::RefPosition, WnnInput::RefVelocity, WnnInput::RefAcceleration, WnnInput::Phase,
                        WnnInput::AnklePosition, WnnInput::AnkleVelocity})
    names.emplace_back(to_string(x));
  if (auto v = r.get("inputs")) {
    const std::string p = r.sub("inputs");
    if (!v->IsSequence()) {
      ctx.add(p, fmt::format("must be a list of input names ({}), got {}", list_of(names), describe(*v)));
    } else {
      std::vector<WnnInput> in;
      for (std::size_t i = 0; i < v->size(); ++i) {
        const YAML::Node e = (*v)[i];
        WnnInput x{};
        if (e.IsScalar() && wnn_input_from_string(e.Scalar(), x)) in.push_back(x);
        else
          ctx.add(index(p, i), fmt::format("unknown WNN input {}{}; known: {}", describe(e),
                                           e.IsScalar() ? suggestion(e.Scalar(), names) : "", list_of(names)));
      }
      w.inputs = in;
    }
  }
  if (auto v = r.get("input_scale")) {
    const std::string p = r.sub("input_scale");
    if (!v->IsSequence()) {
      ctx.add(p, "must be a list of numbers (one per input), got " + describe(*v));
    } else {
      std::vector<double> sc(v->size(), 1.0);
      for (std::size_t i = 0; i < v->size(); ++i) read_double(ctx, (*v)[i], index(p, i), sc[i]);
      w.input_scale = sc;
    }
  }
  opt_int(ctx, r, "nodes", w.nodes);
  opt_double(ctx, r, "centre_min", w.centre_min);
  opt_double(ctx, r, "centre_max", w.centre_max);
  opt_double(ctx, r, "dilation_min", w.dilation_min);
  opt_double(ctx, r, "dilation_max", w.dilation_max);
  if (auto v = r.get("seed")) read_u64(ctx, *v, r.sub("seed"), w.seed);
  if (auto v = r.get("grid_inputs")) {
    const std::string p = r.sub("grid_inputs");
    if (!v->IsSequence() || v->size() > static_cast<std::size_t>(WnnParams::kMaxInputs)) {
      ctx.add(p, fmt::format("must be a list of at most {} input indices, got {}", WnnParams::kMaxInputs,
                             describe(*v)));
    } else {
      std::vector<int> g(v->size(), 0);
      for (std::size_t i = 0; i < v->size(); ++i) read_int(ctx, (*v)[i], index(p, i), g[i]);
      w.grid_inputs = g;
    }
  }
  r.finish();
}

void read_smc(Ctx& ctx, const YAML::Node& n, const std::string& path, ControllerKind kind, SmcParams& p) {
  MapReader r(ctx, n, path, kSmcKeys);
  if (!r.ok()) return;
  opt_vec4(ctx, r, "lambda1", p.lambda1);
  opt_vec4(ctx, r, "lambda2", p.lambda2);
  opt_vec4(ctx, r, "k", p.k);
  opt_double(ctx, r, "phi", p.phi);
  if (kind == ControllerKind::Smc) {
    // The classical SMC has neither observer nor compensator (ControllerSpec::build
    // forces them off); a key that would have no effect is an error, not a silent no-op.
    for (const char* key : {"observer", "compensator", "lambda_c", "lambda_e", "sigma", "dead_zone", "wnn"})
      if (r.has(key))
        ctx.add(r.sub(key), "not used by kind smc (the classical SMC has no WNN observer or compensator; use kind "
                            "hybrid_smc), got " + describe(*r.get(key)));
  } else {
    opt_bool(ctx, r, "observer", p.observer);
    opt_bool(ctx, r, "compensator", p.compensator);
    opt_vec4(ctx, r, "lambda_c", p.lambda_c);
    opt_vec4(ctx, r, "lambda_e", p.lambda_e);
    opt_vec4(ctx, r, "sigma", p.sigma);
    opt_vec4(ctx, r, "dead_zone", p.dead_zone);
    if (auto v = r.get("wnn")) read_wnn(ctx, *v, r.sub("wnn"), p.wnn);
  }
  r.finish();
}

void read_ctc(Ctx& ctx, const YAML::Node& n, const std::string& path, CtcParams& p) {
  MapReader r(ctx, n, path, kCtcKeys);
  if (!r.ok()) return;
  opt_vec4(ctx, r, "kp", p.kp);
  opt_vec4(ctx, r, "kd", p.kd);
  r.finish();
}

ControllerSpec default_controller(ControllerKind kind) {
  ControllerSpec c;
  c.kind = kind;
  c.name = to_string(kind);
  c.smc = kind == ControllerKind::Smc ? SmcParams::classical() : SmcParams::paper_hybrid();
  return c;
}

void read_controllers(Ctx& ctx, const YAML::Node& n, std::vector<ControllerSpec>& out) {
  if (!n.IsSequence()) {
    ctx.add("controllers", "must be a list of controllers, got " + describe(n));
    return;
  }
  if (n.size() == 0) {
    ctx.add("controllers", "at least one controller is required, got an empty list (omit the key for the paper's three)");
    return;
  }
  out.clear();
  std::map<std::string, std::size_t> names;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string path = index("controllers", i);
    const YAML::Node c = n[i];
    MapReader probe(ctx, c, path, {"name", "kind", "ctc", "smc"});
    if (!probe.ok()) continue;
    std::optional<ControllerKind> kind;
    if (auto k = probe.get("kind")) {
      ControllerKind kk{};
      if (k->IsScalar() && controller_kind_from_string(k->Scalar(), kk)) kind = kk;
      else
        ctx.add(path + ".kind", "must be one of ctc, smc, hybrid_smc, got " + describe(*k) +
                                    (k->IsScalar() ? suggestion(k->Scalar(), {"ctc", "smc", "hybrid_smc"}) : ""));
    } else {
      ctx.add(path + ".kind", "required (one of ctc, smc, hybrid_smc)");
    }
    ControllerSpec spec = default_controller(kind.value_or(ControllerKind::HybridSmc));
    if (auto nm = probe.get("name")) read_name(ctx, *nm, path + ".name", spec.name);
    if (kind) {
      const auto it = names.find(spec.name);
      if (it != names.end())
        ctx.add(path + ".name", fmt::format("duplicate controller name '{}' (also controllers[{}]){}", spec.name,
                                            it->second, probe.has("name") ? "" : " (the name defaults to the kind)"));
      else
        names.emplace(spec.name, i);
    }
    // Gains: `ctc:` for kind ctc, `smc:` for smc and hybrid_smc.
    std::map<std::string, std::string> hints;
    for (const auto& k : kCtcKeys) hints[k] = fmt::format("gains go under 'ctc:' ({}.ctc.{})", path, k);
    for (const auto& k : kSmcKeys) hints[k] = fmt::format("gains go under 'smc:' ({}.smc.{})", path, k);
    if (kind == ControllerKind::Ctc) {
      if (auto g = probe.get("ctc")) read_ctc(ctx, *g, path + ".ctc", spec.ctc);
      if (probe.has("smc")) ctx.add(path + ".smc", "not used by kind ctc (its gains go under 'ctc:')");
    } else if (kind) {
      if (auto g = probe.get("smc")) read_smc(ctx, *g, path + ".smc", *kind, spec.smc);
      if (probe.has("ctc"))
        ctx.add(path + ".ctc", fmt::format("not used by kind {} (its gains go under 'smc:')", to_string(*kind)));
    }
    probe.finish(hints);
    if (kind == ControllerKind::Ctc) add_prefixed(ctx, spec.ctc.problems(path + ".ctc."));
    else if (kind) add_prefixed(ctx, spec.smc.problems(path + ".smc."));
    out.push_back(spec);
  }
}

// Problems that need several sections (and valid numbers) at once.
void cross_checks(Ctx& ctx, const Scenario& sc) {
  for (int i = 0; i < 5; ++i) {
    if (!std::isfinite(sc.initial_q_offset[i]))
      ctx.add(fmt::format("initial.q_offset[{}]", i), fmt::format("must be finite, got {}", sc.initial_q_offset[i]));
    if (!std::isfinite(sc.initial_dq_offset[i]))
      ctx.add(fmt::format("initial.dq_offset[{}]", i), fmt::format("must be finite, got {}", sc.initial_dq_offset[i]));
  }
  std::vector<std::string> sim = sc.sim.problems("sim.");
  for (auto& p : sim)
    if (p.rfind("sim.limits[", 0) == 0) p = "sim.joint_limits" + p.substr(std::string("sim.limits").size());
  add_prefixed(ctx, sim);
  if (sim.empty()) {
    const double steps = sc.sim.duration_s / sc.sim.dt_s * (sc.sim.mode == SimMode::Sampled ? sc.sim.substeps : 1);
    if (steps > kMaxSteps)
      ctx.add("sim.duration_s", fmt::format("at most {:g} integration steps per run (duration_s / dt_s{}), got "
                                            "duration_s = {} with dt_s = {}",
                                            kMaxSteps, sc.sim.mode == SimMode::Sampled ? " * substeps" : "",
                                            sc.sim.duration_s, sc.sim.dt_s));
    else if (sc.sim.duration_s / sc.sim.dt_s / sc.sim.record_every > kMaxRecordedSamples)
      ctx.add("sim.record_every", fmt::format("at most {:g} recorded samples per run (duration_s / dt_s / "
                                              "record_every); raise record_every, got {}",
                                              kMaxRecordedSamples, sc.sim.record_every));
    if (sc.sim.substeps > kMaxSubsteps)
      ctx.add("sim.substeps", fmt::format("must be <= {}, got {}", kMaxSubsteps, sc.sim.substeps));
  }
  const auto gait_problems = sc.gait.problems("gait.");
  const auto model_problems = sc.model.problems();
  const auto law_problems = sc.uncertainty.problems("uncertainty.");
  add_prefixed(ctx, gait_problems);
  add_prefixed(ctx, law_problems);  // model problems were added with their YAML paths by read_model
  if (gait_problems.empty() && sc.gait.period_s > kMaxPeriodS)
    ctx.add("gait.period_s", fmt::format("must be <= {} s, got {}", kMaxPeriodS, sc.gait.period_s));
  else if (gait_problems.empty() && model_problems.empty()) {
    try {
      ClockGait g(sc.gait, sc.model);
    } catch (const std::exception& e) {
      add_exception_lines(ctx, e.what(), "invalid gait", "gait");
    }
  }
  if (model_problems.empty() && law_problems.empty()) {
    try {
      TruePlant p(sc.model, sc.uncertainty);
    } catch (const std::exception& e) {
      add_exception_lines(ctx, e.what(), "invalid uncertainty law", "uncertainty");
    }
  }
}

std::string format_error(const std::string& source, const std::vector<std::string>& problems) {
  std::string msg = fmt::format("{}: invalid scenario ({} problem{}):", source, problems.size(),
                                problems.size() == 1 ? "" : "s");
  for (const auto& p : problems) msg += "\n  " + p;
  return msg;
}

// ---------------------------------------------------------------------------
// Writing.

YAML::Node num(double v) {
  if (std::isnan(v)) return YAML::Node(".nan");
  if (std::isinf(v)) return YAML::Node(v > 0 ? ".inf" : "-.inf");
  return YAML::Node(fmt::format("{}", v));  // shortest text that reads back to the same double
}

YAML::Node str(const std::string& s) {
  YAML::Node n(s);
  n.SetTag("!");  // always quoted in the text, so a name like "true" or "1" stays a string
  return n;
}

template <typename V>
YAML::Node num_list(const V& v, int n) {
  YAML::Node out(YAML::NodeType::Sequence);
  for (int i = 0; i < n; ++i) out.push_back(num(v[i]));
  out.SetStyle(YAML::EmitterStyle::Flow);
  return out;
}

YAML::Node vec4_or_scalar(const Vec4& v) {
  if ((v.array() == v[0]).all()) return num(v[0]);
  return num_list(v, 4);
}

YAML::Node controller_yaml(const ControllerSpec& c) {
  YAML::Node n;
  n["name"] = str(c.name);
  n["kind"] = to_string(c.kind);
  if (c.kind == ControllerKind::Ctc) {
    n["ctc"]["kp"] = vec4_or_scalar(c.ctc.kp);
    n["ctc"]["kd"] = vec4_or_scalar(c.ctc.kd);
    return n;
  }
  YAML::Node s;
  s["lambda1"] = vec4_or_scalar(c.smc.lambda1);
  s["lambda2"] = vec4_or_scalar(c.smc.lambda2);
  s["k"] = vec4_or_scalar(c.smc.k);
  s["phi"] = num(c.smc.phi);
  if (c.kind == ControllerKind::HybridSmc) {
    s["observer"] = c.smc.observer ? "true" : "false";
    s["compensator"] = c.smc.compensator ? "true" : "false";
    s["lambda_c"] = vec4_or_scalar(c.smc.lambda_c);
    s["lambda_e"] = vec4_or_scalar(c.smc.lambda_e);
    s["sigma"] = vec4_or_scalar(c.smc.sigma);
    s["dead_zone"] = vec4_or_scalar(c.smc.dead_zone);
    const WnnParams& w = c.smc.wnn;
    YAML::Node wn;
    YAML::Node in(YAML::NodeType::Sequence);
    for (auto x : w.inputs) in.push_back(to_string(x));
    in.SetStyle(YAML::EmitterStyle::Flow);
    wn["inputs"] = in;
    YAML::Node scale(YAML::NodeType::Sequence);
    for (double x : w.input_scale) scale.push_back(num(x));
    scale.SetStyle(YAML::EmitterStyle::Flow);
    wn["input_scale"] = scale;
    wn["nodes"] = std::to_string(w.nodes);
    wn["centre_min"] = num(w.centre_min);
    wn["centre_max"] = num(w.centre_max);
    wn["dilation_min"] = num(w.dilation_min);
    wn["dilation_max"] = num(w.dilation_max);
    wn["seed"] = std::to_string(w.seed);
    YAML::Node grid(YAML::NodeType::Sequence);
    for (int g : w.grid_inputs) grid.push_back(std::to_string(g));
    grid.SetStyle(YAML::EmitterStyle::Flow);
    wn["grid_inputs"] = grid;
    s["wnn"] = wn;
  }
  n["smc"] = s;
  return n;
}

void emit(YAML::Emitter& e, const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map:
      if (n.Style() == YAML::EmitterStyle::Flow) e << YAML::Flow;
      e << YAML::BeginMap;
      for (auto it = n.begin(); it != n.end(); ++it) {
        e << YAML::Key << it->first.Scalar() << YAML::Value;
        emit(e, it->second);
      }
      e << YAML::EndMap;
      break;
    case YAML::NodeType::Sequence:
      if (n.Style() == YAML::EmitterStyle::Flow) e << YAML::Flow;
      e << YAML::BeginSeq;
      for (auto it = n.begin(); it != n.end(); ++it) emit(e, *it);
      e << YAML::EndSeq;
      break;
    case YAML::NodeType::Scalar:
      if (n.Tag() == "!") e << YAML::DoubleQuoted << n.Scalar();
      else e << n.Scalar();
      break;
    default: e << YAML::Null; break;
  }
}

// ---------------------------------------------------------------------------
// Overrides.

struct Segment {
  bool is_index = false;
  std::string key;
  std::size_t idx = 0;
};

std::string segments_text(const std::vector<Segment>& segs, std::size_t upto) {
  std::string s;
  for (std::size_t i = 0; i < upto && i < segs.size(); ++i)
    s += segs[i].is_index ? fmt::format("[{}]", segs[i].idx) : (s.empty() ? "" : ".") + segs[i].key;
  return s;
}

// "a.b[2].c" -> segments; empty on a malformed path (message in err).
std::vector<Segment> parse_path(const std::string& path, std::string& err) {
  std::vector<Segment> segs;
  std::size_t i = 0;
  bool expect_key = true;
  while (i < path.size()) {
    if (segs.size() >= kMaxOverrideSegments) {
      err = fmt::format("path has more than {} parts", kMaxOverrideSegments);
      return {};
    }
    if (path[i] == '[') {
      if (segs.empty()) {
        err = "path must start with a key";
        return {};
      }
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos || close == i + 1) {
        err = fmt::format("malformed index at column {}", i + 1);
        return {};
      }
      const std::string num_text = path.substr(i + 1, close - i - 1);
      std::size_t v = 0;
      const auto r = std::from_chars(num_text.data(), num_text.data() + num_text.size(), v);
      if (r.ec != std::errc() || r.ptr != num_text.data() + num_text.size() || v > 100000) {
        err = fmt::format("index must be a non-negative integer, got '[{}]'", num_text);
        return {};
      }
      segs.push_back({true, "", v});
      i = close + 1;
      expect_key = false;
      continue;
    }
    if (path[i] == '.') {
      if (segs.empty() || expect_key) {
        err = fmt::format("empty key at column {}", i + 1);
        return {};
      }
      ++i;
      expect_key = true;
      continue;
    }
    if (!expect_key) {
      err = fmt::format("expected '.' or '[' at column {}", i + 1);
      return {};
    }
    std::size_t j = i;
    while (j < path.size() && (std::isalnum(static_cast<unsigned char>(path[j])) || path[j] == '_')) ++j;
    if (j == i) {
      err = fmt::format("unexpected character '{}' at column {} (keys are letters, digits and '_')",
                        quote_short(std::string(1, path[i])), i + 1);
      return {};
    }
    segs.push_back({false, path.substr(i, j - i), 0});
    i = j;
    expect_key = false;
  }
  if (segs.empty() || expect_key) {
    err = "path is empty or ends with '.'";
    return {};
  }
  return segs;
}

// A default that can stand in for a missing node (not null, not undefined).
bool usable(const YAML::Node& n) { return n.IsDefined() && !n.IsNull(); }

YAML::Node child_of_default(const YAML::Node& def, const Segment& s) {
  if (!usable(def)) return YAML::Node();
  if (s.is_index) {
    if (def.IsSequence() && s.idx < def.size()) return def[s.idx];
    return YAML::Node();
  }
  if (def.IsMap()) {
    for (auto it = def.begin(); it != def.end(); ++it)
      if (it->first.Scalar() == s.key) return it->second;
  }
  return YAML::Node();
}

YAML::Node default_controller_yaml(const YAML::Node& elem, const YAML::Node& fallback) {
  if (elem.IsMap()) {
    for (auto it = elem.begin(); it != elem.end(); ++it) {
      ControllerKind k{};
      if (it->first.IsScalar() && it->first.Scalar() == "kind" && it->second.IsScalar() &&
          controller_kind_from_string(it->second.Scalar(), k))
        return controller_yaml(default_controller(k));
    }
  }
  return fallback;
}

}  // namespace

// ---------------------------------------------------------------------------

ScenarioError::ScenarioError(std::string source, std::vector<std::string> problems)
    : std::invalid_argument(format_error(source, problems)), source_(std::move(source)), problems_(std::move(problems)) {}

Scenario scenario_from_yaml(const YAML::Node& root, const std::string& source) {
  Ctx ctx;
  Scenario sc = Scenario::paper();
  sc.description.clear();
  MapReader r(ctx, root, "",
              {"name", "description", "model", "uncertainty", "gait", "initial", "sim", "trials", "controllers"});
  if (!r.ok()) throw ScenarioError(source, ctx.problems);
  if (auto v = r.get("name")) read_name(ctx, *v, "name", sc.name);
  if (auto v = r.get("description")) read_string(ctx, *v, "description", sc.description);
  // The gait first: its period is the default of the torso-mass period and of the duration.
  if (auto v = r.get("gait")) read_gait(ctx, *v, sc.gait);
  const double period = std::isfinite(sc.gait.period_s) && sc.gait.period_s > 0 ? sc.gait.period_s : 0.6;
  sc.uncertainty = UncertaintyLaw::paper(period);
  sc.sim.duration_s = period;
  if (auto v = r.get("model")) read_model(ctx, *v, sc.model);
  else add_prefixed(ctx, sc.model.problems("model."));
  if (auto v = r.get("uncertainty")) read_uncertainty(ctx, *v, period, sc.uncertainty);
  if (auto v = r.get("initial")) read_initial(ctx, *v, sc.initial_q_offset, sc.initial_dq_offset);
  if (auto v = r.get("sim")) read_sim(ctx, *v, sc.sim);
  if (auto v = r.get("trials")) read_int(ctx, *v, "trials", sc.trials);
  if (auto v = r.get("controllers")) read_controllers(ctx, *v, sc.controllers);
  r.finish();
  if (sc.trials < 1 || sc.trials > 100000) ctx.add("trials", fmt::format("must lie in 1..100000, got {}", sc.trials));
  cross_checks(ctx, sc);
  if (!ctx.problems.empty()) throw ScenarioError(source, ctx.problems);
  return sc;
}

YAML::Node load_yaml_file(const std::filesystem::path& path) {
  const std::string src = path.string();
  std::ifstream f(path, std::ios::binary);
  if (!f) throw ScenarioError(src, {src + ": cannot open the file"});
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string text = ss.str();
  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(text);
  } catch (const YAML::Exception& e) {
    // yaml-cpp marks are 0-based; editors count from 1.
    throw ScenarioError(src, {fmt::format("{}:{}:{}: YAML syntax error: {}", src, e.mark.line + 1, e.mark.column + 1,
                                          e.msg)});
  }
  if (docs.size() != 1)
    throw ScenarioError(src, {fmt::format("{}: must hold exactly one YAML document, got {}", src, docs.size())});
  return docs.front();
}

Scenario load_scenario_file(const std::filesystem::path& path) { return load_scenario_file(path, {}); }

Scenario load_scenario_file(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
  YAML::Node root = load_yaml_file(path);
  std::vector<std::string> problems;
  for (const auto& o : overrides) {
    try {
      apply_override(root, o);
    } catch (const ScenarioError& e) {
      problems.insert(problems.end(), e.problems().begin(), e.problems().end());
    }
  }
  if (!problems.empty()) throw ScenarioError(path.string(), problems);
  // A file without a name is named after the file (so its outputs do not land in out/paper).
  bool has_name = false;
  if (root.IsMap())
    for (auto it = root.begin(); it != root.end(); ++it)
      if (it->first.IsScalar() && it->first.Scalar() == "name") has_name = true;
  Scenario sc = scenario_from_yaml(root, path.string());
  if (!has_name) {
    const std::string stem = path.stem().string();
    sc.name = valid_file_name(stem) ? stem : "scenario";
  }
  return sc;
}

void apply_override(YAML::Node& root, const std::string& assignment) {
  const std::string src = "--set";
  const auto eq = assignment.find('=');
  if (eq == std::string::npos)
    throw ScenarioError(src, {fmt::format("{}: must be path=value (e.g. sim.dt_s=0.0005)", quote_short(assignment))});
  const std::string path_text = assignment.substr(0, eq);
  const std::string value_text = assignment.substr(eq + 1);
  std::string err;
  const auto segs = parse_path(path_text, err);
  if (segs.empty()) throw ScenarioError(src, {fmt::format("{}: bad path: {}", quote_short(path_text), err)});
  const std::string where = segments_text(segs, segs.size());
  if (value_text.find_first_not_of(" \t") == std::string::npos)
    throw ScenarioError(src, {where + ": missing value after '='"});
  YAML::Node value;
  try {
    value = YAML::Load(value_text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(src, {fmt::format("{}: value {} is not valid YAML: {}", where, quote_short(value_text), e.msg)});
  }
  if (!value || value.IsNull()) throw ScenarioError(src, {where + ": missing value (got null)"});
  if (!root || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw ScenarioError(src, {where + ": the scenario's top level is not a map"});

  // Walk (creating maps as needed) with the defaults alongside, so an index into a
  // list the file left out (the paper's controllers, a 4-gain vector given as one
  // number) starts from what the loader would have used.
  const Scenario paper = Scenario::paper();
  YAML::Node def = scenario_to_yaml(paper);
  YAML::Node cur;
  cur.reset(root);
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const Segment& s = segs[i];
    const bool last = i + 1 == segs.size();
    const std::string here = segments_text(segs, i + 1);
    YAML::Node next_def = child_of_default(def, s);
    if (i == 1 && segs[0].key == "controllers" && s.is_index)
      next_def = default_controller_yaml(cur.IsSequence() && s.idx < cur.size() ? cur[s.idx] : YAML::Node(), next_def);
    if (s.is_index) {
      double ignored = 0.0;
      const bool def_is_list = usable(def) && def.IsSequence();
      const bool def_is_vec4_number =
          usable(def) && def.IsScalar() && def.Tag() != "!" && parse_number(def.Scalar(), ignored);
      if (cur.IsScalar() && (def_is_list || def_is_vec4_number)) {
        // One number standing for all entries (a vec4 written as one number): expand it first.
        const YAML::Node one = YAML::Clone(cur);
        YAML::Node seq(YAML::NodeType::Sequence);
        const std::size_t n = def_is_list ? def.size() : 4;
        for (std::size_t k = 0; k < n; ++k) seq.push_back(YAML::Clone(one));
        seq.SetStyle(YAML::EmitterStyle::Flow);
        cur = seq;
      }
      if (!cur.IsSequence())
        throw ScenarioError(src, {fmt::format("{}: cannot index {}, it is {}", here, segments_text(segs, i),
                                              describe(cur))});
      if (s.idx > cur.size() || (s.idx == cur.size() && cur.size() >= kMaxListAppend))
        throw ScenarioError(src, {fmt::format("{}: index out of range (the list has {} item{}; use [{}] to append)",
                                              here, cur.size(), cur.size() == 1 ? "" : "s", cur.size())});
      if (s.idx == cur.size()) cur.push_back(YAML::Node(YAML::NodeType::Null));
      if (last) {
        cur[s.idx] = value;
        return;
      }
      YAML::Node child;
      child.reset(cur[s.idx]);
      if (!child || child.IsNull()) {
        cur[s.idx] = usable(next_def) ? YAML::Clone(next_def)
                                      : YAML::Node(segs[i + 1].is_index ? YAML::NodeType::Sequence : YAML::NodeType::Map);
        child.reset(cur[s.idx]);
      }
      cur.reset(child);
    } else {
      if (cur.IsScalar() && i == 1 && segs[0].key == "uncertainty" &&
          (cur.Scalar() == "none" || cur.Scalar() == "paper")) {
        // `uncertainty: none` then a single field: start from that law, written out.
        Scenario base = paper;
        if (cur.Scalar() == "none") base.uncertainty = UncertaintyLaw::none();
        cur = YAML::Clone(scenario_to_yaml(base)["uncertainty"]);
      }
      if (cur.IsNull()) cur = YAML::Node(YAML::NodeType::Map);
      if (!cur.IsMap())
        throw ScenarioError(src, {fmt::format("{}: cannot set key '{}', {} is {}", here, s.key,
                                              segments_text(segs, i), describe(cur))});
      YAML::Node found;
      bool have = false;
      for (auto it = cur.begin(); it != cur.end(); ++it)
        if (it->first.IsScalar() && it->first.Scalar() == s.key) {
          found.reset(it->second);
          have = true;
        }
      if (last) {
        cur[s.key] = value;
        return;
      }
      if (!have || !found || found.IsNull()) {
        const bool next_is_index = segs[i + 1].is_index;
        cur[s.key] = usable(next_def) ? YAML::Clone(next_def)
                              : YAML::Node(next_is_index ? YAML::NodeType::Sequence : YAML::NodeType::Map);
        found.reset(cur[s.key]);
      }
      cur.reset(found);
    }
    def.reset(next_def);
  }
}

YAML::Node scenario_to_yaml(const Scenario& sc) {
  YAML::Node root;
  root["name"] = str(sc.name);
  root["description"] = str(sc.description);

  YAML::Node model;
  model["gravity_mps2"] = num(sc.model.gravity_mps2);
  YAML::Node links(YAML::NodeType::Sequence);
  for (int i = 0; i < 5; ++i) {
    YAML::Node l;
    l["mass_kg"] = num(sc.model.link[i].mass_kg);
    l["inertia_kgm2"] = num(sc.model.link[i].inertia_kgm2);
    l["length_m"] = num(sc.model.link[i].length_m);
    l["com_m"] = num(sc.model.link[i].com_m);
    l.SetStyle(YAML::EmitterStyle::Flow);
    links.push_back(l);
  }
  model["links"] = links;
  root["model"] = model;

  const UncertaintyLaw& u = sc.uncertainty;
  YAML::Node un;
  un["mass_factor"] = num_list(u.mass_factor, 5);
  un["length_factor"] = num_list(u.length_factor, 5);
  un["torso_mass_amplitude"] = num(u.torso_mass_amplitude);
  un["torso_mass_period_s"] = num(u.torso_mass_period_s);
  YAML::Node dist(YAML::NodeType::Sequence);
  for (const auto& d : u.disturbance) {
    YAML::Node x;
    x["amplitude"] = num(d.amplitude);
    x["omega_radps"] = num(d.omega_radps);
    x["phase_rad"] = num(d.phase_rad);
    x.SetStyle(YAML::EmitterStyle::Flow);
    dist.push_back(x);
  }
  un["disturbance"] = dist;
  root["uncertainty"] = un;

  YAML::Node g;
  g["step_length_m"] = num(sc.gait.step_length_m);
  g["period_s"] = num(sc.gait.period_s);
  g["hip_height_m"] = num(sc.gait.hip_height_m);
  g["clearance_m"] = num(sc.gait.clearance_m);
  g["torso_angle_rad"] = num(sc.gait.torso_angle_rad);
  g["pendulum_length_m"] = num(sc.gait.pendulum_length_m);
  root["gait"] = g;

  root["initial"]["q_offset"] = num_list(sc.initial_q_offset, 5);
  root["initial"]["dq_offset"] = num_list(sc.initial_dq_offset, 5);

  const SimOptions& s = sc.sim;
  YAML::Node sim;
  sim["mode"] = to_string(s.mode);
  sim["dt_s"] = num(s.dt_s);
  sim["duration_s"] = num(s.duration_s);
  sim["substeps"] = std::to_string(s.substeps);
  sim["record_every"] = std::to_string(s.record_every);
  sim["min_hip_height_m"] = num(s.min_hip_height_m);
  sim["joint_limits"]["lower"] = num_list(s.limits.lower, 5);
  sim["joint_limits"]["upper"] = num_list(s.limits.upper, 5);
  sim["torque_limit"] = vec4_or_scalar(s.torque_limit);
  sim["contact"]["mu"] = num(s.contact.mu);
  sim["stop_on_contact_violation"] = s.stop_on_contact_violation ? "true" : "false";
  root["sim"] = sim;

  root["trials"] = std::to_string(sc.trials);
  YAML::Node ctrls(YAML::NodeType::Sequence);
  for (const auto& c : sc.controllers) ctrls.push_back(controller_yaml(c));
  root["controllers"] = ctrls;
  return root;
}

std::string scenario_to_yaml_text(const Scenario& sc) {
  YAML::Emitter e;
  e.SetIndent(2);
  emit(e, scenario_to_yaml(sc));
  return "# Resolved scenario: every key, defaults included (docs/SCENARIO.md).\n"
         "# `biped run` on this file reproduces the run exactly.\n" +
         std::string(e.c_str()) + "\n";
}

}  // namespace biped::io
