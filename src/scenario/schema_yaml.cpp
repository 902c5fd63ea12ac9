// The strict YAML reader and the resolved-dump writer, both derived from the
// structs' describe() (schema/visitor.hpp): a key is named once, in describe().
#include "biped/scenario/schema_yaml.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "biped/control/registry.hpp"

namespace biped::schema {

namespace yaml = io::yaml;
using yaml::describe;
using yaml::index;
using yaml::MapReader;
using yaml::Problems;

std::string Visitor::as_written(const char* key, double v) const {
  (void)key;
  return fmt::format("{}", v);
}

namespace {

std::string choice_text(const std::vector<std::string>& options) {
  if (options.size() == 2) return fmt::format("'{}' or '{}'", options[0], options[1]);
  return "one of " + yaml::list_of(options);
}

class Reader final : public Visitor {
 public:
  Reader(Problems& p, const MapReader& r) : p_(p), r_(r) {}
  std::vector<std::string> known;
  std::map<std::string, std::size_t>* per_section = nullptr;  // problems found in each section

  void number(const Key& k, double& v, const Range& range) override {
    if (auto n = get(k)) yaml::read_number(p_, *n, sub(k), range, v);
  }
  void numbers(const Key& k, double* v, int n, bool one_for_all, const Range& range) override {
    if (auto x = get(k)) yaml::read_numbers(p_, *x, sub(k), static_cast<std::size_t>(n), one_for_all, range, v);
  }
  void integer(const Key& k, int& v, long long lo, long long hi) override {
    if (auto n = get(k)) yaml::read_int(p_, *n, sub(k), lo, hi, v);
  }
  void u64(const Key& k, std::uint64_t& v) override {
    if (auto n = get(k)) yaml::read_u64(p_, *n, sub(k), v);
  }
  void flag(const Key& k, bool& v) override {
    if (auto n = get(k)) yaml::read_bool(p_, *n, sub(k), v);
  }
  void text(const Key& k, std::string& v) override {
    if (auto n = get(k)) yaml::read_string(p_, *n, sub(k), v);
  }
  void name(const Key& k, std::string& v) override {
    if (auto n = get(k)) yaml::read_name(p_, *n, sub(k), v);
  }
  void choice(const Key& k, std::string& v, const std::vector<std::string>& options) override {
    auto n = get(k);
    if (!n) return;
    if (n->IsScalar() && std::find(options.begin(), options.end(), n->Scalar()) != options.end()) {
      v = n->Scalar();
      return;
    }
    p_.add(sub(k), "must be " + choice_text(options) + ", got " + describe(*n) +
                       (n->IsScalar() ? yaml::suggestion(n->Scalar(), options) : ""));
  }
  void choice_list(const Key& k, std::vector<std::string>& v, std::size_t min, std::size_t max,
                   const std::vector<std::string>& options, const char* noun) override {
    auto n = get(k);
    if (!n) return;
    const std::string path = sub(k);
    if (!n->IsSequence() || n->size() < min || n->size() > max) {
      p_.add(path, fmt::format("must be a list of {}..{} {} names ({}), got {}", min, max, noun, yaml::list_of(options),
                               describe(*n)));
      return;
    }
    std::vector<std::string> out;
    for (std::size_t i = 0; i < n->size(); ++i) {
      const YAML::Node e = (*n)[i];
      if (e.IsScalar() && std::find(options.begin(), options.end(), e.Scalar()) != options.end())
        out.push_back(e.Scalar());
      else
        p_.add(index(path, i),
               fmt::format("unknown {} {}{}; known: {}", noun, describe(e),
                           e.IsScalar() ? yaml::suggestion(e.Scalar(), options) : "", yaml::list_of(options)));
    }
    v = out;
  }
  void number_list(const Key& k, std::vector<double>& v, std::size_t max, const Range& range) override {
    read_list(k, v, max, "numbers", 1.0,
              [&](const YAML::Node& e, const std::string& at, double& x) { yaml::read_number(p_, e, at, range, x); });
  }
  void integer_list(const Key& k, std::vector<int>& v, std::size_t max, long long lo, long long hi) override {
    read_list(k, v, max, "integers", 0,
              [&](const YAML::Node& e, const std::string& at, int& x) { yaml::read_int(p_, e, at, lo, hi, x); });
  }
  void section(const Key& k, const Body& body, const char* shorthand) override {
    const std::size_t before = p_.count();
    if (auto n = get(k)) read_yaml(p_, *n, sub(k), body, shorthand);
    if (per_section) (*per_section)[k.name] = p_.count() - before;
  }
  void rows(const Key& k, const Rows& rows, const RowBody& row) override {
    auto n = get(k);
    if (!n) return;
    const std::string path = sub(k);
    if (rows.none_word && n->IsScalar() && n->Scalar() == rows.none_word) {
      if (rows.none) rows.none();
      return;
    }
    if (rows.max > 0) {  // a list of 0..max
      if (!n->IsSequence() || n->size() > static_cast<std::size_t>(rows.max)) {
        p_.add(path, fmt::format("must be a list of at most {} {}, got {}", rows.max, rows.row_doc, describe(*n)));
        return;
      }
      rows.resize(static_cast<int>(n->size()));
      for (std::size_t i = 0; i < n->size(); ++i)
        read_yaml(p_, (*n)[i], index(path, i), [&](Visitor& v) { row(v, static_cast<int>(i)); });
      return;
    }
    const auto count = static_cast<std::size_t>(rows.count);
    if (n->IsSequence() && n->size() == count) {
      for (int i = 0; i < rows.count; ++i)
        read_yaml(p_, (*n)[static_cast<std::size_t>(i)], index(path, static_cast<std::size_t>(i)),
                  [&](Visitor& v) { row(v, i); });
      return;
    }
    if (n->IsMap() && !rows.names.empty()) {
      MapReader named(p_, *n, path, rows.names);
      if (!named.ok()) return;
      for (int i = 0; i < rows.count; ++i)
        if (auto r = named.get(rows.names[static_cast<std::size_t>(i)]))
          read_yaml(p_, *r, yaml::join(path, rows.names[static_cast<std::size_t>(i)]), [&](Visitor& v) { row(v, i); });
      named.finish();
      return;
    }
    std::string alt;
    if (!rows.names.empty()) alt += " or a map by name (" + yaml::list_of(rows.names) + ")";
    if (rows.none_word) alt += fmt::format(" or '{}'", rows.none_word);
    p_.add(path, fmt::format("must be a list of {} {}{}, got {}", rows.count, rows.row_doc, alt, describe(*n)));
  }
  void controllers(const Key& k, std::vector<ControllerSpec>& out) override {
    auto n = get(k);
    if (!n) return;
    const std::string path = sub(k);
    if (!n->IsSequence()) {
      p_.add(path, "must be a list of controllers, got " + describe(*n));
      return;
    }
    if (n->size() == 0) {
      p_.add(path, "at least one controller is required, got an empty list (omit the key for the default)");
      return;
    }
    out.clear();
    std::map<std::string, std::size_t> names;
    auto named = [](const YAML::Node& entry) {
      for (auto it = entry.begin(); it != entry.end(); ++it)
        if (it->first.IsScalar() && it->first.Scalar() == "name") return true;
      return false;
    };
    for (std::size_t i = 0; i < n->size(); ++i) {
      const std::string at = index(path, i);
      std::optional<ControllerSpec> spec = read_controller(p_, (*n)[i], at);
      if (!spec) continue;
      const auto it = names.find(spec->name);
      if (it != names.end())
        p_.add(at + ".name",
               fmt::format("duplicate controller name '{}' (also {}){}", spec->name, index(path, it->second),
                           named((*n)[i]) ? "" : " (the name defaults to the kind)"));
      else
        names.emplace(spec->name, i);
      out.push_back(std::move(*spec));
    }
  }

  bool reading() const override { return true; }
  bool given(const char* key) const override { return r_.has(key); }
  std::string as_written(const char* key, double v) const override {
    if (auto n = r_.get(key)) return yaml::written(*n);
    return fmt::format("{}", v);
  }
  void problem(const std::string& key, const std::string& msg) override {
    p_.add(key.empty() ? (r_.path().empty() ? "<top level>" : r_.path()) : r_.sub(key), msg);
  }
  std::size_t problem_count() const override { return p_.count(); }
  std::string path() const override { return r_.path(); }

 private:
  std::optional<YAML::Node> get(const Key& k) {
    known.emplace_back(k.name);
    return r_.get(k.name);
  }
  std::string sub(const Key& k) const { return r_.sub(k.name); }
  // A list of at most `max` elements, each read at its index by `read_one`.
  template <typename T, typename F>
  void read_list(const Key& k, std::vector<T>& v, std::size_t max, const char* what, T fill, F read_one) {
    auto n = get(k);
    if (!n) return;
    const std::string path = sub(k);
    if (!n->IsSequence() || n->size() > max) {
      p_.add(path, fmt::format("must be a list of at most {} {}, got {}", max, what, describe(*n)));
      return;
    }
    std::vector<T> out(n->size(), fill);
    for (std::size_t i = 0; i < n->size(); ++i) read_one((*n)[i], index(path, i), out[i]);
    v = out;
  }
  Problems& p_;
  const MapReader& r_;
};

// Records the keys a body names (and nothing else).
class KeyCollector final : public Visitor {
 public:
  std::vector<std::string> keys;
  void number(const Key& k, double&, const Range&) override { keys.emplace_back(k.name); }
  void numbers(const Key& k, double*, int, bool, const Range&) override { keys.emplace_back(k.name); }
  void integer(const Key& k, int&, long long, long long) override { keys.emplace_back(k.name); }
  void u64(const Key& k, std::uint64_t&) override { keys.emplace_back(k.name); }
  void flag(const Key& k, bool&) override { keys.emplace_back(k.name); }
  void text(const Key& k, std::string&) override { keys.emplace_back(k.name); }
  void name(const Key& k, std::string&) override { keys.emplace_back(k.name); }
  void choice(const Key& k, std::string&, const std::vector<std::string>&) override { keys.emplace_back(k.name); }
  void choice_list(const Key& k, std::vector<std::string>&, std::size_t, std::size_t, const std::vector<std::string>&,
                   const char*) override {
    keys.emplace_back(k.name);
  }
  void number_list(const Key& k, std::vector<double>&, std::size_t, const Range&) override {
    keys.emplace_back(k.name);
  }
  void integer_list(const Key& k, std::vector<int>&, std::size_t, long long, long long) override {
    keys.emplace_back(k.name);
  }
  void section(const Key& k, const Body&, const char*) override { keys.emplace_back(k.name); }
  void rows(const Key& k, const Rows&, const RowBody&) override { keys.emplace_back(k.name); }
  void controllers(const Key& k, std::vector<ControllerSpec>&) override { keys.emplace_back(k.name); }
};

YAML::Node flow(YAML::Node n) {
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

class Writer final : public Visitor {
 public:
  YAML::Node node{YAML::NodeType::Map};

  void number(const Key& k, double& v, const Range&) override { put(k, yaml_number(v)); }
  void numbers(const Key& k, double* v, int n, bool one_for_all, const Range&) override {
    // A vec4 (one per actuated joint) is written as one number when all four are equal.
    if (one_for_all && n == 4 && std::all_of(v, v + n, [&](double x) { return x == v[0]; }))
      return put(k, yaml_number(v[0]));
    YAML::Node s(YAML::NodeType::Sequence);
    for (int i = 0; i < n; ++i) s.push_back(yaml_number(v[i]));
    put(k, flow(s));
  }
  void integer(const Key& k, int& v, long long, long long) override { put(k, YAML::Node(std::to_string(v))); }
  void u64(const Key& k, std::uint64_t& v) override { put(k, YAML::Node(std::to_string(v))); }
  void flag(const Key& k, bool& v) override { put(k, YAML::Node(v ? "true" : "false")); }
  void text(const Key& k, std::string& v) override { put(k, yaml_string(v)); }
  void name(const Key& k, std::string& v) override { put(k, yaml_string(v)); }
  void choice(const Key& k, std::string& v, const std::vector<std::string>&) override { put(k, YAML::Node(v)); }
  void choice_list(const Key& k, std::vector<std::string>& v, std::size_t, std::size_t, const std::vector<std::string>&,
                   const char*) override {
    YAML::Node s(YAML::NodeType::Sequence);
    for (const auto& x : v) s.push_back(YAML::Node(x));
    put(k, flow(s));
  }
  void number_list(const Key& k, std::vector<double>& v, std::size_t, const Range&) override {
    YAML::Node s(YAML::NodeType::Sequence);
    for (double x : v) s.push_back(yaml_number(x));
    put(k, flow(s));
  }
  void integer_list(const Key& k, std::vector<int>& v, std::size_t, long long, long long) override {
    YAML::Node s(YAML::NodeType::Sequence);
    for (int x : v) s.push_back(YAML::Node(std::to_string(x)));
    put(k, flow(s));
  }
  void section(const Key& k, const Body& body, const char*) override { put(k, write_yaml(body)); }
  void rows(const Key& k, const Rows& rows, const RowBody& row) override {
    YAML::Node s(YAML::NodeType::Sequence);
    for (int i = 0; i < rows.count; ++i) s.push_back(flow(write_yaml([&](Visitor& v) { row(v, i); })));
    put(k, s);
  }
  void controllers(const Key& k, std::vector<ControllerSpec>& v) override {
    YAML::Node s(YAML::NodeType::Sequence);
    for (const auto& c : v) s.push_back(controller_yaml(c));
    put(k, s);
  }

 private:
  void put(const Key& k, const YAML::Node& n) {
    if (k.written) node[k.name] = n;
  }
};

}  // namespace

void read_yaml(Problems& p, const YAML::Node& node_in, const std::string& path, const Body& body, const char* shorthand,
               const std::map<std::string, std::string>& unused, std::map<std::string, std::size_t>* per_section) {
  // (yaml-cpp nodes are references: assigning to one that aliases node_in would rewrite the caller's tree.)
  YAML::Node expanded(YAML::NodeType::Map);
  const bool use_shorthand = shorthand && node_in.IsScalar();
  if (use_shorthand) expanded[shorthand] = node_in;
  MapReader r(p, use_shorthand ? expanded : node_in, path, {});
  if (!r.ok()) return;
  Reader reader(p, r);
  reader.per_section = per_section;
  body(reader);
  std::map<std::string, std::string> hints;
  for (const auto& [key, why] : unused)
    if (auto n = r.get(key)) hints[key] = why + ", got " + describe(*n);
  r.know(reader.known);
  r.finish(hints);
}

std::optional<ControllerSpec> read_controller(Problems& p, const YAML::Node& c, const std::string& path) {
  std::vector<std::string> known{"name", "kind"};
  for (const auto* t : controller_types())
    if (std::find(known.begin(), known.end(), t->params_key) == known.end()) known.push_back(t->params_key);
  MapReader probe(p, c, path, known);
  if (!probe.ok()) return std::nullopt;
  const std::vector<std::string> kinds = controller_kinds();
  const ControllerType* type = nullptr;
  if (auto k = probe.get("kind")) {
    if (k->IsScalar()) type = find_controller_type(k->Scalar());
    if (!type)
      p.add(path + ".kind", "must be one of " + yaml::list_of(kinds) + ", got " + describe(*k) +
                                (k->IsScalar() ? yaml::suggestion(k->Scalar(), kinds) : ""));
  } else {
    p.add(path + ".kind", "required (one of " + yaml::list_of(kinds) + ")");
  }
  std::string name = type ? type->kind : "";
  if (auto nm = probe.get("name")) yaml::read_name(p, *nm, path + ".name", name);
  // A parameter written beside `kind` instead of under its kind's key.
  std::map<std::string, std::string> hints;
  auto hint_keys = [&](const ControllerType& t) {
    std::any params = t.defaults;
    for (const auto& key : keys_of([&](Visitor& v) { t.describe(v, params); }))
      hints.emplace(key, fmt::format("gains go under '{}:' ({}.{}.{})", t.params_key, path, t.params_key, key));
  };
  if (type) hint_keys(*type);
  for (const auto* t : controller_types()) hint_keys(*t);
  std::optional<ControllerSpec> spec;
  if (type) {
    spec = ControllerSpec::of_kind(type->kind, name);
    if (auto g = probe.get(type->params_key))
      read_yaml(
          p, *g, path + "." + type->params_key, [&](Visitor& v) { type->describe(v, spec->params); }, nullptr,
          type->unused_keys);
    for (std::size_t i = 2; i < known.size(); ++i)
      if (known[i] != type->params_key && probe.has(known[i]))
        p.add(path + "." + known[i],
              fmt::format("not used by kind {} (its gains go under '{}:')", type->kind, type->params_key));
  }
  probe.finish(hints);
  return spec;
}

YAML::Node write_yaml(const Body& body) {
  Writer w;
  body(w);
  return w.node;
}

YAML::Node controller_yaml(const ControllerSpec& c) {
  YAML::Node n;
  n["name"] = yaml_string(c.name);
  n["kind"] = c.kind;
  const ControllerType& t = c.type();
  std::any params = c.params;
  n[t.params_key] = write_yaml([&](Visitor& v) { t.describe(v, params); });
  return n;
}

std::vector<std::string> keys_of(const Body& body) {
  KeyCollector k;
  body(k);
  return k.keys;
}

YAML::Node yaml_number(double v) {
  if (std::isnan(v)) return YAML::Node(".nan");
  if (std::isinf(v)) return YAML::Node(v > 0 ? ".inf" : "-.inf");
  return YAML::Node(fmt::format("{}", v));  // shortest text that reads back to the same double
}

YAML::Node yaml_string(const std::string& s) {
  YAML::Node n(s);
  n.SetTag("!");  // always quoted in the text, so a name like "true" or "1" stays a string
  return n;
}

void emit_yaml(YAML::Emitter& e, const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map:
      if (n.Style() == YAML::EmitterStyle::Flow) e << YAML::Flow;
      e << YAML::BeginMap;
      for (auto it = n.begin(); it != n.end(); ++it) {
        e << YAML::Key << it->first.Scalar() << YAML::Value;
        emit_yaml(e, it->second);
      }
      e << YAML::EndMap;
      break;
    case YAML::NodeType::Sequence:
      if (n.Style() == YAML::EmitterStyle::Flow) e << YAML::Flow;
      e << YAML::BeginSeq;
      for (auto it = n.begin(); it != n.end(); ++it) emit_yaml(e, *it);
      e << YAML::EndSeq;
      break;
    case YAML::NodeType::Scalar:
      if (n.Tag() == "!")
        e << YAML::DoubleQuoted << n.Scalar();
      else
        e << n.Scalar();
      break;
    default: e << YAML::Null; break;
  }
}

}  // namespace biped::schema
