// The bounded YAML reading and the strict value readers shared by every loader.
#include "biped/io/yaml_read.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fmt/format.h>
#include <sstream>
#include <type_traits>
#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>

#include "biped/io/output.hpp"

namespace biped::io {

namespace {

// Counts nodes (aliases expanded: a shared node is counted at every place it
// appears) and nesting, stopping at the first bound exceeded.
struct TreeCount {
  std::size_t nodes = 0;
  bool too_many = false, too_deep = false;
  bool visit(const YAML::Node& n, int depth) {
    if (++nodes > kMaxYamlNodes) return !(too_many = true);
    if (!n.IsSequence() && !n.IsMap()) return true;
    if (depth >= kMaxYamlDepth) return !(too_deep = true);
    if (n.IsSequence()) {
      for (const auto& x : n)
        if (!visit(x, depth + 1)) return false;
    } else {
      for (auto it = n.begin(); it != n.end(); ++it)
        if (!visit(it->first, depth + 1) || !visit(it->second, depth + 1)) return false;
    }
    return true;
  }
};

// Parses without building anything (to count the documents of a stream).
struct IgnoreEvents : YAML::EventHandler {
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

}  // namespace

namespace {
// One problem about the file itself ("FILE: cannot open the file (...)") is the
// whole message, on one line; otherwise a header and one problem per line.
std::string scenario_error_text(const std::string& source, const std::vector<std::string>& problems,
                                std::size_t omitted, const std::string& what) {
  if (problems.size() == 1 && omitted == 0 && problems[0].rfind(source + ": ", 0) == 0) return problems[0];
  return problem_list_text(source + ": invalid " + what, problems, omitted);
}
}  // namespace

ScenarioError::ScenarioError(std::string source, std::vector<std::string> problems, std::size_t omitted,
                             const std::string& what)
    : std::invalid_argument(scenario_error_text(source, problems, omitted, what)),
      source_(std::move(source)),
      problems_(std::move(problems)),
      omitted_(omitted) {}

std::string problem_list_text(const std::string& header, const std::vector<std::string>& problems,
                              std::size_t omitted) {
  const std::size_t total = problems.size() + omitted;
  std::string msg = fmt::format("{} ({} problem{}):", header, total, total == 1 ? "" : "s");
  const std::size_t shown = std::min(problems.size(), kMaxListedProblems);
  for (std::size_t i = 0; i < shown; ++i) msg += "\n  " + problems[i];
  if (total > shown) msg += fmt::format("\n  ... and {} more", total - shown);
  return msg;
}

std::string read_input_file(const std::filesystem::path& path) {
  const std::string src = display_path(path);
  auto fail = [&](const std::string& what) -> std::string { throw ScenarioError(src, {src + ": " + what}); };
  // O_NONBLOCK: opening a named pipe must not wait for a writer (it is rejected below).
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return fail(fmt::format("cannot open the file ({})", std::strerror(errno)));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) return fail(fmt::format("cannot read the file ({})", std::strerror(errno)));
  if (S_ISDIR(st.st_mode)) return fail("is a directory, not a file");
  if (!S_ISREG(st.st_mode)) return fail("is not a regular file (a device, pipe or socket cannot be an input)");
  const auto too_big = [&](std::uintmax_t size) {
    return fail(fmt::format("is {} bytes; an input file may have at most {} bytes (1 MiB)", size, kMaxInputFileBytes));
  };
  if (static_cast<std::uintmax_t>(st.st_size) > kMaxInputFileBytes)
    return too_big(static_cast<std::uintmax_t>(st.st_size));
  std::string text;
  char buf[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      return fail(fmt::format("cannot read the file ({})", std::strerror(errno)));
    }
    if (n == 0) break;
    text.append(buf, static_cast<std::size_t>(n));
    if (text.size() > kMaxInputFileBytes) return too_big(text.size());  // it grew while being read
  }
  return text;
}

std::string control_character_problem(const std::string& text, const std::string& source) {
  std::size_t line = 1, column = 1;
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7f)
      return fmt::format("{}:{}:{}: control character 0x{:02x} (YAML allows only tab, line feed and carriage return)",
                         source, line, column, c);
    if (c == '\n')
      ++line, column = 1;
    else
      ++column;
  }
  return "";
}

YAML::Node parse_yaml_text(const std::string& text, const std::string& source) {
  if (const std::string bad = control_character_problem(text, source); !bad.empty()) throw ScenarioError(source, {bad});
  YAML::Node doc;
  try {
    // Count the documents first, stopping at two: YAML::LoadAll never returns on
    // some malformed streams (a lone ','; yaml-cpp issue #1040).
    std::istringstream in(text);
    YAML::Parser parser(in);
    IgnoreEvents ignore;
    std::size_t docs = 0;
    while (docs < 2 && parser.HandleNextDocument(ignore)) ++docs;
    if (docs != 1)
      throw ScenarioError(source, {fmt::format("{}: must hold exactly one YAML document, got {}{}", source, docs,
                                               docs == 2 ? " or more" : "")});
    doc = YAML::Load(text);
  } catch (const YAML::DeepRecursion&) {
    throw ScenarioError(source, {source + ": " + yaml_depth_problem()});
  } catch (const YAML::Exception& e) {
    // yaml-cpp marks are 0-based; editors count from 1.
    throw ScenarioError(
        source, {fmt::format("{}:{}:{}: YAML syntax error: {}", source, e.mark.line + 1, e.mark.column + 1, e.msg)});
  }
  if (const std::string p = yaml_bound_problem(doc); !p.empty()) throw ScenarioError(source, {source + ": " + p});
  return doc;
}

YAML::Node load_yaml_file(const std::filesystem::path& path) {
  return parse_yaml_text(read_input_file(path), display_path(path));
}

std::string yaml_bound_problem(const YAML::Node& n) {
  TreeCount c;
  if (c.visit(n, 0)) return "";
  return c.too_deep ? yaml_depth_problem() : yaml_nodes_problem();
}

std::string yaml_depth_problem() {
  return fmt::format("nested more than {} levels deep (lists and maps; the limit of an input file)", kMaxYamlDepth);
}

std::string yaml_nodes_problem() {
  return fmt::format("more than {} YAML nodes with every alias expanded (the limit of an input file)", kMaxYamlNodes);
}

namespace yaml {

std::string number_text(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  return fmt::format("{}", v);
}

std::string integer_range_text(long long lo, long long hi) {
  return hi == std::numeric_limits<int>::max() ? fmt::format("must be >= {}", lo)
                                               : fmt::format("must lie in {}..{}", lo, hi);
}

void Problems::add_line(const std::string& line) {
  ++count_;
  if (list_.size() < kMaxListedProblems) list_.push_back(line);
}

std::string join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }
std::string index(const std::string& path, std::size_t i) { return fmt::format("{}[{}]", path, i); }

std::string printable(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size();) {
    if (out.size() >= 60) return out + "...";
    const auto c = static_cast<unsigned char>(s[i]);
    // The length of a valid UTF-8 sequence starting here (0: not one).
    std::size_t n = c >= 0x20 && c < 0x7f    ? 1
                    : c >= 0xc2 && c < 0xe0  ? 2
                    : c >= 0xe0 && c < 0xf0  ? 3
                    : c >= 0xf0 && c <= 0xf4 ? 4
                                             : 0;
    for (std::size_t k = 1; k < n; ++k)
      if (i + k >= s.size() || (static_cast<unsigned char>(s[i + k]) & 0xc0) != 0x80) n = 0;
    if (n == 0) {
      out += fmt::format("\\x{:02x}", c);
      ++i;
    } else {
      out.append(s, i, n);
      i += n;
    }
  }
  return out;
}

std::string quoted(const std::string& s) { return "'" + printable(s) + "'"; }

std::string describe(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Undefined: return "nothing";
    case YAML::NodeType::Null: return "null";
    case YAML::NodeType::Scalar: return (n.Tag() == "!" ? "string " : "") + quoted(n.Scalar());
    case YAML::NodeType::Sequence: return fmt::format("a list of {} item{}", n.size(), n.size() == 1 ? "" : "s");
    case YAML::NodeType::Map: return fmt::format("a map of {} key{}", n.size(), n.size() == 1 ? "" : "s");
  }
  return "?";
}

std::string written(const YAML::Node& n) { return is_plain_scalar(n) ? printable(n.Scalar()) : describe(n); }

namespace {
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const bool same =
          std::tolower(static_cast<unsigned char>(a[i - 1])) == std::tolower(static_cast<unsigned char>(b[j - 1]));
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (same ? 0 : 1)});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string bound_text(double v) { return fmt::format("{}", v); }
}  // namespace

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
    // Overflow: not a number (rather than silently inf); underflow is 0.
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

bool is_plain_scalar(const YAML::Node& n) { return n.IsScalar() && n.Tag() != "!"; }

MapReader::MapReader(Problems& p, const YAML::Node& node, std::string path, std::vector<std::string> known)
    : p_(p), path_(std::move(path)), known_(std::move(known)) {
  const std::string where = path_.empty() ? "<top level>" : path_;
  if (!node.IsMap()) {
    p_.add(where, "must be a map, got " + describe(node));
    ok_ = false;
    return;
  }
  for (auto it = node.begin(); it != node.end(); ++it) {
    const YAML::Node k = it->first;
    if (!k.IsScalar()) {
      p_.add(where, "keys must be plain names, got " + describe(k));
      continue;
    }
    const std::string key = k.Scalar();
    if (entries_.count(key)) {
      p_.add(sub(printable(key)), "duplicate key");
      continue;
    }
    entries_.emplace(key, it->second);
    order_.push_back(key);
  }
}

std::optional<YAML::Node> MapReader::get(const std::string& key) const {
  const auto it = entries_.find(key);
  if (it == entries_.end()) return std::nullopt;
  return it->second;
}

void MapReader::finish(const std::map<std::string, std::string>& hint) const {
  for (const auto& key : order_) {
    if (std::find(known_.begin(), known_.end(), key) != known_.end()) continue;
    const auto h = hint.find(key);
    if (h != hint.end())
      p_.add(sub(key), h->second);
    else
      p_.add(sub(printable(key)),
             fmt::format("unknown key{}; known keys here: {}", suggestion(key, known_), list_of(known_)));
  }
}

bool Range::contains(double v) const {
  if (std::isnan(v) || (std::isinf(v) && !allow_inf)) return false;
  return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
}

std::string Range::requirement(double v) const {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  std::string r;
  if (!text.empty())
    r = text;
  else if (has_lo && has_hi)
    r = fmt::format("must lie in {}{}, {}{}", lo_open ? '(' : '[', bound_text(lo), bound_text(hi), hi_open ? ')' : ']');
  else if (has_lo || has_hi) {
    const std::string bound = has_lo ? fmt::format("{} {}", lo_open ? ">" : ">=", bound_text(lo))
                                     : fmt::format("{} {}", hi_open ? "<" : "<=", bound_text(hi));
    r = (!std::isfinite(v) && !allow_inf ? "must be finite and " : "must be ") + bound;
  } else {
    r = allow_inf ? "must not be .nan" : "must be finite";
  }
  return r + note;
}

namespace {
Range bounds(double lo, double hi, bool lo_open, bool hi_open) {
  Range r;
  r.lo = lo;
  r.hi = hi;
  r.lo_open = lo_open;
  r.hi_open = hi_open;
  return r;
}
}  // namespace

Range finite() { return Range{}; }
Range above(double lo, double hi) { return bounds(lo, hi, true, false); }
Range at_least(double lo, double hi) { return bounds(lo, hi, false, false); }
Range between_open(double lo, double hi) { return bounds(lo, hi, true, true); }

namespace limits {
Range gravity() { return above(0.0, 100.0); }
Range mass() { return above(0.0, 1000.0); }
Range inertia() { return above(0.0, 1000.0); }
Range length() { return above(0.0, 10.0); }
Range mass_factor() { return above(0.0, 100.0); }
Range length_factor() { return above(0.0, 10.0); }
Range torso_mass_amplitude() {
  Range r = between_open(-1.0, 1.0);
  r.note = " so the mass stays positive";
  return r;
}
}  // namespace limits

bool read_double(Problems& p, const YAML::Node& n, const std::string& path, double& out) {
  double v = 0.0;
  if (!is_plain_scalar(n) || !parse_number(n.Scalar(), v)) {
    std::string extra;
    if (n.IsScalar() && n.Tag() == "!" && parse_number(n.Scalar(), v))
      extra = " (remove the quotes)";
    else if (n.IsScalar() && (n.Scalar() == "inf" || n.Scalar() == "-inf" || n.Scalar() == "infinity"))
      extra = " (write infinity as .inf)";
    else if (n.IsScalar() && (n.Scalar() == "nan" || n.Scalar() == "NaN"))
      extra = " (not-a-number is .nan)";
    p.add(path, "must be a number, got " + describe(n) + extra);
    return false;
  }
  out = v;
  return true;
}

bool read_number(Problems& p, const YAML::Node& n, const std::string& path, const Range& r, double& out) {
  double v = 0.0;
  if (!read_double(p, n, path, v)) return false;
  if (!r.contains(v)) {
    p.add(path, r.requirement(v) + ", got " + written(n));
    return false;
  }
  out = v;
  return true;
}

namespace {
// An integer literal: an optional '+' (or '-' for a signed T), then digits.
// `overflow`: well formed but outside T's range.
template <typename T>
bool parse_integral(const YAML::Node& n, T& v, bool& overflow) {
  overflow = false;
  if (!is_plain_scalar(n) || n.Scalar().empty()) return false;
  const std::string& s = n.Scalar();
  const char* b = s.data() + (s[0] == '+' ? 1 : 0);
  const char* e = s.data() + s.size();
  if (b == e || (std::is_unsigned_v<T> && *b == '-')) return false;
  const auto r = std::from_chars(b, e, v);
  if (r.ptr != e) return false;
  overflow = r.ec == std::errc::result_out_of_range;
  return r.ec == std::errc() || overflow;
}
}  // namespace

bool read_int(Problems& p, const YAML::Node& n, const std::string& path, long long lo, long long hi, int& out) {
  long long v = 0;
  bool overflow = false;
  if (!parse_integral(n, v, overflow)) {
    p.add(path, "must be an integer, got " + describe(n));
    return false;
  }
  if (overflow)
    v = n.Scalar()[0] == '-' ? std::numeric_limits<long long>::min() : std::numeric_limits<long long>::max();
  hi = std::min<long long>(hi, std::numeric_limits<int>::max());
  lo = std::max<long long>(lo, std::numeric_limits<int>::min());
  if (v < lo || v > hi) {
    p.add(path, integer_range_text(lo, hi) + ", got " + written(n));
    return false;
  }
  out = static_cast<int>(v);
  return true;
}

bool read_u64(Problems& p, const YAML::Node& n, const std::string& path, std::uint64_t& out) {
  std::uint64_t v = 0;
  bool overflow = false;
  if (!parse_integral(n, v, overflow) || overflow) {
    p.add(path, "must be an integer in 0..18446744073709551615, got " + describe(n));
    return false;
  }
  out = v;
  return true;
}

bool read_bool(Problems& p, const YAML::Node& n, const std::string& path, bool& out) {
  if (is_plain_scalar(n)) {
    const std::string& s = n.Scalar();
    if (s == "true" || s == "True" || s == "TRUE") return out = true, true;
    if (s == "false" || s == "False" || s == "FALSE") return out = false, true;
  }
  p.add(path, "must be true or false, got " + describe(n));
  return false;
}

bool read_string(Problems& p, const YAML::Node& n, const std::string& path, std::string& out) {
  if (!n.IsScalar()) {
    p.add(path, "must be a string, got " + describe(n));
    return false;
  }
  out = n.Scalar();
  return true;
}

bool valid_name(const std::string& s) {
  if (s.empty() || s.size() > 100 || s == "." || s == ".." || s[0] == '.') return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
}

bool read_name(Problems& p, const YAML::Node& n, const std::string& path, std::string& out) {
  std::string s;
  if (!read_string(p, n, path, s)) return false;
  if (!valid_name(s)) {
    p.add(path, "must be 1..100 letters, digits, '_', '-' or '.' (not starting with '.'; it names files), got " +
                    yaml::quoted(s));
    return false;
  }
  out = s;
  return true;
}

bool read_numbers(Problems& p, const YAML::Node& n, const std::string& path, std::size_t count, bool allow_scalar,
                  const Range& r, double* out) {
  if (allow_scalar && n.IsScalar()) {
    double v = 0.0;
    if (!read_number(p, n, path, r, v)) return false;
    std::fill(out, out + count, v);
    return true;
  }
  if (!n.IsSequence() || n.size() != count) {
    p.add(path, fmt::format("must be a list of {} numbers{}, got {}", count, allow_scalar ? " (or one number)" : "",
                            describe(n)));
    return false;
  }
  bool ok = true;
  for (std::size_t i = 0; i < count; ++i) ok = read_number(p, n[i], index(path, i), r, out[i]) && ok;
  return ok;
}

std::string element_path(const YAML::Node& n, const std::string& path, std::size_t i) {
  return n.IsSequence() ? index(path, i) : path;
}

}  // namespace yaml
}  // namespace biped::io
