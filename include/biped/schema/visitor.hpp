#pragma once
// One description per parameter struct, in the way Drake's Serialize does it:
// `describe(Visitor&, T&)` names every field once, with its key, unit, range and
// one line of documentation, and the visitors derive everything else from it:
//   - schema::YamlReader: the strict reader (unknown and duplicate keys, quoted
//     numbers, integer ranges, the path and the value as written in every message);
//   - schema::YamlWriter: the resolved dump (every key, defaults included);
//   - schema::DocWriter: the key tables of docs/SCENARIO.md (`biped schema --markdown`);
//   - schema::set_value: one value set by its path (campaign samples).
// A check that involves several keys of a section is written once in the
// section's describe() too: it runs only while reading (`v.reading()`), and
// reports on the key the user wrote (`v.given`, `v.as_written`).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "biped/io/yaml_read.hpp"

namespace biped {
struct ControllerSpec;
}

namespace biped::schema {

using io::yaml::Range;

// A key of a section: its name in a file, the unit of its value, what it is.
struct Key {
  const char* name;
  const char* unit = "";
  const char* doc = "";
  bool written = true;  // false: read (and documented) but not in the resolved dump (a shorthand)
};

class Visitor;
using Body = std::function<void(Visitor&)>;
using RowBody = std::function<void(Visitor&, int)>;

// A fixed number of maps under one key (links, disturbance rows).
struct Rows {
  int count = 5;
  std::vector<std::string> names;   // non-empty: the file may also give them as a map by these names
  const char* none_word = nullptr;  // a scalar that stands for every row at zero: `none` is then called
  std::function<void()> none;
  const char* row_doc = "";  // how to write a row, for messages ("{amplitude_Nm, omega_radps, phase_rad}")
  // max > 0: a list of 0..max rows instead of exactly `count` (count is then the
  // current size): a reader calls resize(n) before reading them, and row(v, -1)
  // must describe a default row (the docs' table).
  int max = 0;
  std::function<void(int)> resize;
};

class Visitor {
 public:
  virtual ~Visitor() = default;
  virtual void number(const Key& k, double& v, const Range& r) = 0;
  // `n` numbers; with one_for_all a single number stands for all of them.
  virtual void numbers(const Key& k, double* v, int n, bool one_for_all, const Range& r) = 0;
  virtual void integer(const Key& k, int& v, long long lo, long long hi) = 0;
  virtual void u64(const Key& k, std::uint64_t& v) = 0;
  virtual void flag(const Key& k, bool& v) = 0;
  virtual void text(const Key& k, std::string& v) = 0;
  // A name that names files and folders: 1..100 letters, digits, '_', '-', '.'.
  virtual void name(const Key& k, std::string& v) = 0;
  virtual void choice(const Key& k, std::string& v, const std::vector<std::string>& options) = 0;
  // A list of min..max entries, each one of `options`.
  virtual void choice_list(const Key& k, std::vector<std::string>& v, std::size_t min, std::size_t max,
                           const std::vector<std::string>& options, const char* noun = "name") = 0;
  virtual void number_list(const Key& k, std::vector<double>& v, std::size_t max, const Range& r) = 0;
  virtual void integer_list(const Key& k, std::vector<int>& v, std::size_t max, long long lo, long long hi) = 0;
  // A nested map; with `shorthand`, a scalar X stands for {shorthand: X}.
  virtual void section(const Key& k, const Body& body, const char* shorthand = nullptr) = 0;
  virtual void rows(const Key& k, const Rows& rows, const RowBody& row) = 0;
  // A list of controllers, each {name, kind, <its parameters>} (control/registry.hpp).
  virtual void controllers(const Key& k, std::vector<ControllerSpec>& v) = 0;

  // Checks across keys (see the header comment). Only a reader reports.
  virtual bool reading() const { return false; }
  virtual bool given(const char* key) const {
    (void)key;
    return false;
  }
  // The value of `key` as the file wrote it, or `v` printed when it was not given.
  virtual std::string as_written(const char* key, double v) const;
  // A problem at `key` of the current section ("" = the section itself).
  virtual void problem(const std::string& key, const std::string& msg) { (void)key, (void)msg; }
  // The number of problems found so far (to check only what read cleanly).
  virtual std::size_t problem_count() const { return 0; }
  // The path of the current section ("controllers[1].smc"), for messages naming another key.
  virtual std::string path() const { return ""; }
};

// An enumeration through its names: `names[i]` is the name of E(i).
template <typename E>
void enumeration(Visitor& v, const Key& k, E& e, const std::vector<std::string>& names) {
  std::string s = names.at(static_cast<std::size_t>(e));
  v.choice(k, s, names);
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == s) e = static_cast<E>(i);
}

}  // namespace biped::schema
