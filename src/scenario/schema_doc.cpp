// The key tables of docs/SCENARIO.md, derived from describe() like the reader
// and the writer (`biped schema --markdown`; a test checks the doc against it).
#include "biped/scenario/schema_doc.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <sstream>

#include "biped/control/registry.hpp"
#include "biped/scenario/describe.hpp"
#include "biped/scenario/walk_scenario.hpp"

namespace biped::schema {

namespace {

struct Row {
  std::string key, type, unit, def, check, doc;
};
struct Table {
  std::string path;
  std::vector<Row> rows;
  std::string note;   // a paragraph under the heading
  std::string title;  // the heading, when not the path
};

using io::yaml::number_text;

// "must be > 0" -> "> 0", "must lie in (0, 10]" -> "in (0, 10]".
std::string check_of(const Range& r) {
  std::string s = r.requirement(0.0);
  if (s.rfind("must not be ", 0) == 0) return "not " + s.substr(12);
  for (const char* lead : {"must be ", "must lie ", "must "})
    if (s.rfind(lead, 0) == 0) return s.substr(std::string(lead).size());
  return s;
}

std::string code(const std::string& s) { return "`" + s + "`"; }

std::string joined(const std::vector<std::string>& v, const char* sep, bool quoted) {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? sep : "") + (quoted ? code(v[i]) : v[i]);
  return out;
}

std::string numbers_text(const double* v, int n, bool one_for_all) {
  if (one_for_all && std::all_of(v, v + n, [&](double x) { return x == v[0]; })) return number_text(v[0]);
  std::vector<std::string> s;
  for (int i = 0; i < n; ++i) s.push_back(number_text(v[i]));
  return "[" + joined(s, ", ", false) + "]";
}

// Collects the tables of one section and, below it, of its subsections.
class DocWriter final : public Visitor {
 public:
  DocWriter(std::vector<Table>& out, std::string path) : out_(out), index_(out.size()) {
    out_.push_back(Table{std::move(path), {}, "", ""});
  }

  void number(const Key& k, double& v, const Range& r) override { add(k, "number", number_text(v), check_of(r)); }
  void numbers(const Key& k, double* v, int n, bool one_for_all, const Range& r) override {
    add(k, fmt::format("{} numbers{}", n, one_for_all ? " or one for all" : ""), numbers_text(v, n, one_for_all),
        "each " + check_of(r));
  }
  void integer(const Key& k, int& v, long long lo, long long hi) override {
    add(k, "integer", std::to_string(v),
        hi == std::numeric_limits<int>::max() ? fmt::format(">= {}", lo) : fmt::format("{}..{}", lo, hi));
  }
  void u64(const Key& k, std::uint64_t& v) override { add(k, "integer", std::to_string(v), "0..2^64-1"); }
  void flag(const Key& k, bool& v) override { add(k, "bool", v ? "true" : "false", ""); }
  void text(const Key& k, std::string& v) override { add(k, "string", v.empty() ? "\"\"" : v, ""); }
  void name(const Key& k, std::string& v) override {
    add(k, "name", v, "1..100 of `A-Z a-z 0-9 _ - .`, not starting with `.`");
  }
  void choice(const Key& k, std::string& v, const std::vector<std::string>& options) override {
    add(k, "choice", code(v), joined(options, " or ", true));
  }
  void choice_list(const Key& k, std::vector<std::string>& v, std::size_t min, std::size_t max,
                   const std::vector<std::string>& options, const char* noun) override {
    add(k, fmt::format("list of {}..{} {}s", min, max, noun), "[" + joined(v, ", ", false) + "]",
        "each of " + joined(options, ", ", false));
  }
  void number_list(const Key& k, std::vector<double>& v, std::size_t max, const Range& r) override {
    add(k, fmt::format("list of <= {} numbers", max), list_text(v), "each " + check_of(r));
  }
  void integer_list(const Key& k, std::vector<int>& v, std::size_t max, long long lo, long long hi) override {
    add(k, fmt::format("list of <= {} integers", max), list_text(v), fmt::format("each {}..{}", lo, hi));
  }
  void section(const Key& k, const Body& body, const char* shorthand) override {
    add(k, shorthand ? fmt::format("map (a value X: {{{}: X}})", shorthand) : "map", "see below", "");
    DocWriter sub(out_, sub_path(k.name));
    sub.table().note = k.doc;
    body(sub);
  }
  void rows(const Key& k, const Rows& rows, const RowBody& row) override {
    if (rows.max > 0) {  // a list of 0..max: one table of a default row's keys
      add(k, fmt::format("list of <= {}", rows.max), "[]", "");
      std::vector<Table> one;
      DocWriter w(one, "");
      row(w, -1);
      Table t = one[0];
      t.path = sub_path(k.name) + "[i]";
      out_.push_back(std::move(t));
      return;
    }
    std::string type = fmt::format("list of {}", rows.count);
    if (!rows.names.empty()) type += " or map by name";
    if (rows.none_word) type += fmt::format(" or `{}`", rows.none_word);
    add(k, type, "see below", "");
    // One table of the row's keys; a default that differs between rows lists them all.
    std::vector<std::vector<Table>> each(static_cast<std::size_t>(rows.count));
    for (int i = 0; i < rows.count; ++i) {
      DocWriter w(each[static_cast<std::size_t>(i)], "");
      row(w, i);
    }
    Table t = each[0][0];
    t.path = sub_path(k.name) + (rows.names.empty() ? "[i]" : "[i] or ." + joined(rows.names, " / ", false));
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      std::vector<std::string> defs;
      for (const auto& e : each) defs.push_back(e[0].rows[r].def);
      if (std::any_of(defs.begin(), defs.end(), [&](const std::string& d) { return d != defs[0]; }))
        t.rows[r].def = joined(defs, " / ", false);
    }
    out_.push_back(std::move(t));
  }
  void controllers(const Key& k, std::vector<ControllerSpec>& v) override {
    std::vector<std::string> names;
    for (const auto& c : v) names.push_back(c.name);
    add(k, "list", "[" + joined(names, ", ", false) + "]", "non-empty, names unique");
    const std::string at = sub_path(k.name) + "[i]";
    Table entry{at, {}, "", ""};
    entry.rows.push_back({code("kind"), "choice", "", "*required*", joined(controller_kinds(), ", ", true),
                          "a registered controller kind (docs/EXTENDING.md)"});
    entry.rows.push_back(
        {code("name"), "name", "", "the kind", "unique in the scenario", "names the CSV and the summary entry"});
    // One row per parameter key; kinds sharing a struct share its key (smc, hybrid_smc).
    std::vector<std::pair<std::string, std::vector<std::string>>> keys;
    for (const auto* t : controller_types()) {
      auto it = std::find_if(keys.begin(), keys.end(), [&](const auto& e) { return e.first == t->params_key; });
      if (it == keys.end())
        keys.push_back({t->params_key, {t->kind}});
      else
        it->second.push_back(t->kind);
    }
    for (const auto& [key, kinds] : keys)
      entry.rows.push_back({code(key), "map", "", "see below", "kinds " + joined(kinds, ", ", true) + " only",
                            "the parameters of those kinds (an error for the others)"});
    out_.push_back(std::move(entry));
    for (const auto* t : controller_types()) {
      std::any params = t->defaults;
      DocWriter w(out_, fmt::format("{}.{}", at, t->params_key));
      w.table().title = fmt::format("{} (kind `{}`)", code(w.table().path), t->kind);
      w.table().note = fmt::format("Kind `{}` ({}): {}.", t->kind, t->display_name, t->doc);
      t->describe(w, params);
      for (auto& r : w.table().rows) {
        const auto unused = t->unused_keys.find(r.key.substr(1, r.key.size() - 2));
        if (unused != t->unused_keys.end()) r.check = "an error: " + unused->second;
      }
    }
  }

 public:
  Table& table() { return out_[index_]; }

 private:
  std::string sub_path(const std::string& key) const {
    return out_[index_].path.empty() ? key : out_[index_].path + "." + key;
  }
  void add(const Key& k, std::string type, std::string def, std::string check) {
    table().rows.push_back({code(k.name), std::move(type), k.unit, std::move(def), std::move(check), k.doc});
  }
  template <typename T>
  static std::string list_text(const std::vector<T>& v) {
    std::vector<std::string> s;
    for (const auto& x : v) s.push_back(fmt::format("{}", x));
    return "[" + joined(s, ", ", false) + "]";
  }
  std::vector<Table>& out_;
  std::size_t index_;
};

// A table cell: a '|' in the text would end the cell.
std::string cell(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

std::string table_text(const std::string& heading, const std::string& note, const std::vector<Row>& rows) {
  std::ostringstream md;
  md << "### " << heading << "\n\n";
  if (!note.empty()) md << note << "\n\n";
  md << "| key | type | unit | default | check | meaning |\n|---|---|---|---|---|---|\n";
  for (const auto& r : rows)
    md << "| " << cell(r.key) << " | " << cell(r.type) << " | " << cell(r.unit) << " | " << cell(r.def) << " | "
       << cell(r.check) << " | " << cell(r.doc) << " |\n";
  md << "\n";
  return md.str();
}

// Each non-empty table of body, as text.
std::vector<std::string> table_texts(const Body& body) {
  std::vector<Table> tables;
  {
    DocWriter w(tables, "");
    body(w);
  }
  std::vector<std::string> out;
  for (const auto& t : tables)
    if (!t.rows.empty())
      out.push_back(table_text(!t.title.empty() ? t.title
                               : t.path.empty() ? "Top level"
                                                : code(t.path),
                               t.note, t.rows));
  return out;
}

}  // namespace

std::string markdown(const Body& body) {
  std::string md;
  for (const auto& t : table_texts(body)) md += t;
  return md;
}

std::string walk_markdown() {
  Scenario single = Scenario::paper();
  single.description.clear();
  const auto shared = table_texts([&](Visitor& v) { describe(v, single); });
  WalkScenario walk;
  std::string md;
  for (const auto& t : table_texts([&](Visitor& v) { describe(v, walk); }))
    if (std::find(shared.begin(), shared.end(), t) == shared.end()) md += t;
  return md;
}

std::string key_table(const std::string& heading, const std::string& note, const std::vector<KeyDoc>& keys) {
  std::vector<Row> rows;
  for (const auto& k : keys) rows.push_back({code(k.key), k.type, k.unit, k.def, k.check, k.doc});
  return table_text(heading, note, rows);
}

std::string scenario_markdown() {
  Scenario sc = Scenario::paper();
  sc.description.clear();
  return markdown([&](Visitor& v) { describe(v, sc); });
}

}  // namespace biped::schema
