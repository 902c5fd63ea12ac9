#pragma once
// What every loader (single step, walking, campaign) shares: the one function
// that reads a YAML file, bounded before anything is parsed or expanded, and
// the strict readers that turn a node into a value or into a problem
// "path: message, got VALUE", with the path of the key the user wrote
// (`sim.torque_limit[2]`) and VALUE as written (`.nan`, not `nan`).
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>
#include <yaml-cpp/yaml.h>

namespace biped::io {

// Bounds of every input file: a regular file of at most 1 MiB, at most 64
// levels of nested lists and maps, at most 100 000 nodes counted with every
// alias expanded (a billion-laughs document of a few hundred bytes stands for
// billions of nodes; anchors and aliases are otherwise allowed).
inline constexpr std::uintmax_t kMaxInputFileBytes = 1u << 20;
inline constexpr std::size_t kMaxYamlNodes = 100000;
inline constexpr int kMaxYamlDepth = 64;
// At most this many problems are listed; what() then says how many more there are.
inline constexpr std::size_t kMaxListedProblems = 50;

// Thrown by every loader (scenarios, walking, campaigns); what() lists every
// problem (up to kMaxListedProblems), one per line, under "SOURCE: invalid WHAT".
class ScenarioError : public std::invalid_argument {
 public:
  ScenarioError(std::string source, std::vector<std::string> problems, std::size_t omitted = 0,
                const std::string& what = "scenario");
  const std::vector<std::string>& problems() const { return problems_; }
  const std::string& source() const { return source_; }
  std::size_t omitted() const { return omitted_; }  // problems found beyond problems()

 private:
  std::string source_;
  std::vector<std::string> problems_;
  std::size_t omitted_ = 0;
};

// "HEADER (N problems):\n  p1\n  p2 ..." with at most kMaxListedProblems lines and
// "... and K more" after them (`omitted` problems beyond `problems` count too).
std::string problem_list_text(const std::string& header, const std::vector<std::string>& problems,
                              std::size_t omitted = 0);

// The bytes of an input file: a regular file (not a directory, device or pipe)
// of at most kMaxInputFileBytes, checked before reading. Throws ScenarioError
// naming the file (io::display_path) and what is wrong with it.
std::string read_input_file(const std::filesystem::path& path);

// YAML text may hold no control character but tab, line feed and carriage
// return (c-printable); yaml-cpp misreads a NUL byte, and some inputs with one
// never finish parsing. Empty when the text is clean, else
// "SOURCE:LINE:COLUMN: control character 0x00 ...".
std::string control_character_problem(const std::string& text, const std::string& source);

// Exactly one YAML document within the bounds above (and without control characters). Throws ScenarioError; a
// syntax error is "SOURCE:LINE:COLUMN: YAML syntax error: ..." (1-based).
YAML::Node parse_yaml_text(const std::string& text, const std::string& source);

// read_input_file + parse_yaml_text (the source is the displayed path).
YAML::Node load_yaml_file(const std::filesystem::path& path);

// Empty when `n` is within kMaxYamlNodes / kMaxYamlDepth (aliases expanded),
// else what exceeds them. Stops counting at the bound, so it is cheap for any tree.
std::string yaml_bound_problem(const YAML::Node& n);
// The two problems it reports, for trees built otherwise under the same bounds
// (the Python package's dicts): "nested more than ... levels deep ...", "more than ... YAML nodes ...".
std::string yaml_depth_problem();
std::string yaml_nodes_problem();

namespace yaml {

// The problems of one load: every one is counted, the first kMaxListedProblems kept.
class Problems {
 public:
  void add(const std::string& path, const std::string& msg) { add_line(path + ": " + msg); }
  void add_line(const std::string& line);
  bool empty() const { return count_ == 0; }
  std::size_t count() const { return count_; }
  const std::vector<std::string>& list() const { return list_; }
  std::size_t omitted() const { return count_ - list_.size(); }
  [[noreturn]] void raise(const std::string& source) const { throw ScenarioError(source, list_, omitted()); }
  void throw_if_any(const std::string& source) const {
    if (!empty()) raise(source);
  }

 private:
  std::vector<std::string> list_;
  std::size_t count_ = 0;
};

std::string join(const std::string& path, const std::string& key);  // "a.b", or "b" at the top
std::string index(const std::string& path, std::size_t i);          // "a[3]"

// Text for messages: control bytes and bytes that are not UTF-8 as \xNN, at most
// 60 characters. quoted() puts it in single quotes.
std::string printable(const std::string& s);
std::string quoted(const std::string& s);
// What a node is, for "got ...": a scalar quoted ("string '1'" when the file
// quoted it), "a list of N items", "a map of N keys", "null", "nothing".
std::string describe(const YAML::Node& n);
// A scalar as written, unquoted (for range errors of numbers: "got .nan").
std::string written(const YAML::Node& n);
// A double as YAML writes it: .nan, .inf, -.inf, else the shortest text that reads back to it.
std::string number_text(double v);
// The requirement of an integer key: "must lie in lo..hi", or "must be >= lo" when hi is INT_MAX.
std::string integer_range_text(long long lo, long long hi);
// " (did you mean 'x'?)" when one of `known` is close to `got`, else "".
std::string suggestion(const std::string& got, const std::vector<std::string>& known);
std::string list_of(const std::vector<std::string>& v);

// YAML 1.2 core schema, strictly: `1`, `-0.5`, `1e-3`, `.5`, `.inf`, `.nan`; an
// overflowing literal is not a number (never silently inf).
bool parse_number(const std::string& s, double& out);
bool is_plain_scalar(const YAML::Node& n);  // a scalar the file did not quote

// The keys of one map: keys must be plain names, unique and among `known`
// (finish() reports the rest, with the closest known key).
class MapReader {
 public:
  MapReader(Problems& p, const YAML::Node& node, std::string path, std::vector<std::string> known);
  bool ok() const { return ok_; }
  const std::string& path() const { return path_; }
  std::string sub(const std::string& key) const { return join(path_, key); }
  std::optional<YAML::Node> get(const std::string& key) const;
  bool has(const std::string& key) const { return entries_.count(key) != 0; }
  // Replaces the known keys (a reader that learns them while reading: schema::read_yaml).
  void know(std::vector<std::string> keys) { known_ = std::move(keys); }
  // Every key not known; `hint` replaces the message for specific keys.
  void finish(const std::map<std::string, std::string>& hint = {}) const;

 private:
  Problems& p_;
  std::string path_;
  std::vector<std::string> known_;
  std::map<std::string, YAML::Node> entries_;
  std::vector<std::string> order_;
  bool ok_ = true;
};

// The values a number may take. NaN is never accepted; +-inf only with allow_inf.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  bool allow_inf = false;
  std::string text;  // replaces the generated requirement ("must lie in (-pi/2, pi/2)")
  std::string note;  // appended to the requirement, e.g. " (use .inf for none)"
  bool contains(double v) const;
  std::string requirement(double v) const;  // "must be > 0", "must lie in (0, 100]", "must be finite"
};
Range finite();
Range above(double lo, double hi = std::numeric_limits<double>::infinity());     // (lo, hi]
Range at_least(double lo, double hi = std::numeric_limits<double>::infinity());  // [lo, hi]
Range between_open(double lo, double hi);                                        // (lo, hi)

// Sane ranges of the physical parameters, the same in every loader and checked
// before anything is derived from them (a gravity of 1e300 used to surface as
// "foot-to-hip distance -nan m" from the gait check).
namespace limits {
Range gravity();               // (0, 100] m/s^2
Range mass();                  // (0, 1000] kg
Range inertia();               // (0, 1000] kg m^2
Range length();                // (0, 10] m
Range mass_factor();           // (0, 100]
Range length_factor();         // (0, 10]
Range torso_mass_amplitude();  // (-1, 1): the torso mass stays positive
}  // namespace limits

// Each reader records "path: message, got ..." and returns false on a problem
// (out unchanged), so a loader carries on and reports everything at once.
bool read_double(Problems& p, const YAML::Node& n, const std::string& path, double& out);
bool read_number(Problems& p, const YAML::Node& n, const std::string& path, const Range& r, double& out);
bool read_int(Problems& p, const YAML::Node& n, const std::string& path, long long lo, long long hi, int& out);
bool read_u64(Problems& p, const YAML::Node& n, const std::string& path, std::uint64_t& out);
bool read_bool(Problems& p, const YAML::Node& n, const std::string& path, bool& out);
bool read_string(Problems& p, const YAML::Node& n, const std::string& path, std::string& out);
// A name that is also a file or folder name: 1..100 letters, digits, '_', '-', '.', not starting with '.'.
bool valid_name(const std::string& s);
bool read_name(Problems& p, const YAML::Node& n, const std::string& path, std::string& out);
// Exactly `count` numbers, each checked at its index (`path[i]`); with
// allow_scalar one number stands for all and is checked once at `path`.
bool read_numbers(Problems& p, const YAML::Node& n, const std::string& path, std::size_t count, bool allow_scalar,
                  const Range& r, double* out);
// The path a value of read_numbers came from: `path[i]` for a list, `path` for one number.
std::string element_path(const YAML::Node& n, const std::string& path, std::size_t i);

}  // namespace yaml
}  // namespace biped::io
