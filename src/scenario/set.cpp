// set_number: follows a path through describe() to one number and sets it,
// with the range check the reader applies to that key.
#include "biped/scenario/set.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <vector>

#include "biped/control/registry.hpp"

namespace biped::schema {

namespace {

// "a.b[2].c" -> {"a", "b", "[2]", "c"}; false when malformed.
bool split(const std::string& path, std::vector<std::string>& out) {
  std::size_t i = 0;
  while (i < path.size()) {
    if (path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos || close == i + 1) return false;
      out.push_back(path.substr(i, close - i + 1));
      i = close + 1;
      if (i < path.size() && path[i] == '.') ++i;
    } else {
      const std::size_t end = std::min(path.find('.', i), path.find('[', i));
      if (end == i) return false;
      out.push_back(path.substr(i, end == std::string::npos ? std::string::npos : end - i));
      if (end == std::string::npos) break;
      i = path[end] == '.' ? end + 1 : end;
    }
  }
  return !out.empty();
}

// The index of "[i]", or -1.
long index_of(const std::string& token) {
  if (token.size() < 3 || token.front() != '[') return -1;
  long v = 0;
  for (std::size_t i = 1; i + 1 < token.size(); ++i) {
    if (token[i] < '0' || token[i] > '9' || v > 1000000) return -1;
    v = v * 10 + (token[i] - '0');
  }
  return v;
}

using io::yaml::integer_range_text;
using io::yaml::number_text;

class Setter final : public Visitor {
 public:
  Setter(const std::vector<std::string>& tokens, std::size_t at, std::string path, double value)
      : t_(tokens), at_(at), path_(std::move(path)), value_(value) {}
  bool found = false, integer_key = false;
  std::string problem;

  void number(const Key& k, double& v, const Range& r) override {
    if (is(k) && last()) set(v, r, sub(k));
  }
  void numbers(const Key& k, double* v, int n, bool one_for_all, const Range& r) override {
    if (!is(k)) return;
    if (last() && one_for_all) {  // the file wrote one number for all of them
      double x = v[0];
      set(x, r, sub(k));
      if (problem.empty()) std::fill(v, v + n, x);
      return;
    }
    const long i = at_ + 2 == t_.size() ? index_of(t_[at_ + 1]) : -1;
    if (i >= 0 && i < n) set(v[i], r, sub(k) + t_[at_ + 1]);
  }
  void integer(const Key& k, int& v, long long lo, long long hi) override {
    if (!is(k) || !last()) return;
    found = true;
    integer_key = true;
    if (value_ != std::floor(value_) || !std::isfinite(value_))
      problem = fmt::format("{}: must be an integer, got '{}'", sub(k), number_text(value_));
    else if (value_ < static_cast<double>(lo) || value_ > static_cast<double>(hi))
      problem = fmt::format("{}: {}, got {}", sub(k), integer_range_text(lo, hi), number_text(value_));
    else
      v = static_cast<int>(value_);
  }
  void u64(const Key&, std::uint64_t&) override {}
  void flag(const Key&, bool&) override {}
  void text(const Key&, std::string&) override {}
  void name(const Key&, std::string&) override {}
  void choice(const Key&, std::string&, const std::vector<std::string>&) override {}
  void choice_list(const Key&, std::vector<std::string>&, std::size_t, std::size_t, const std::vector<std::string>&,
                   const char*) override {}
  void number_list(const Key& k, std::vector<double>& v, std::size_t, const Range& r) override {
    const long i = is(k) && at_ + 2 == t_.size() ? index_of(t_[at_ + 1]) : -1;
    if (i >= 0 && static_cast<std::size_t>(i) < v.size()) set(v[static_cast<std::size_t>(i)], r, sub(k) + t_[at_ + 1]);
  }
  void integer_list(const Key&, std::vector<int>&, std::size_t, long long, long long) override {}
  void section(const Key& k, const Body& body, const char*) override {
    if (is(k) && !last()) descend(body, at_ + 1, sub(k));
  }
  void rows(const Key& k, const Rows& rows, const RowBody& row) override {
    if (!is(k) || at_ + 2 >= t_.size()) return;
    const std::string& which = t_[at_ + 1];
    long i = index_of(which);
    const auto named = std::find(rows.names.begin(), rows.names.end(), which);
    if (named != rows.names.end()) i = named - rows.names.begin();
    if (i < 0 || i >= rows.count) return;
    const std::string at = sub(k) + (which.front() == '[' ? which : "." + which);
    descend([&](Visitor& v) { row(v, static_cast<int>(i)); }, at_ + 2, at);
  }
  void controllers(const Key& k, std::vector<ControllerSpec>& v) override {
    const long i = is(k) && at_ + 3 < t_.size() ? index_of(t_[at_ + 1]) : -1;
    if (i < 0 || static_cast<std::size_t>(i) >= v.size()) return;
    controller_at(v[static_cast<std::size_t>(i)], at_ + 2, sub(k) + t_[at_ + 1]);
  }

 private:
  bool is(const Key& k) const { return !found && at_ < t_.size() && t_[at_] == k.name; }
  bool last() const { return at_ + 1 == t_.size(); }
  std::string sub(const Key& k) const { return path_.empty() ? k.name : path_ + "." + k.name; }
  void set(double& v, const Range& r, const std::string& at) {
    found = true;
    if (!r.contains(value_))
      problem = fmt::format("{}: {}, got {}", at, r.requirement(value_), number_text(value_));
    else
      v = value_;
  }
  void descend(const Body& body, std::size_t at, const std::string& path) {
    Setter s(t_, at, path, value_);
    body(s);
    found = s.found;
    integer_key = s.integer_key;
    problem = s.problem;
  }
  void controller_at(ControllerSpec& c, std::size_t at, const std::string& path) {
    const ControllerType& type = c.type();
    if (t_[at] != type.params_key) return;
    descend([&](Visitor& v) { type.describe(v, c.params); }, at + 1, path + "." + type.params_key);
  }
  const std::vector<std::string>& t_;
  std::size_t at_;
  std::string path_;
  double value_;
};

}  // namespace

std::string set_number(const Body& body, const std::string& path, double value, bool* is_integer) {
  std::vector<std::string> tokens;
  if (!split(path, tokens)) return path + ": not a path of the schema";
  Setter s(tokens, 0, "", value);
  body(s);
  if (is_integer) *is_integer = s.integer_key;
  if (!s.found) return path + ": not a number key of the schema (only numbers can be sampled)";
  return s.problem;
}

}  // namespace biped::schema
