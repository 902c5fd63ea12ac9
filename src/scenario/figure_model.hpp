#pragma once
// The figure model shared by figures.cpp (the run's figures and their scripts)
// and paper_figures.cpp (the paper's Figs. 4, 6, 7 in its form, the learning
// curve): a finished run as read from its folder, and a figure as panels of
// gnuplot plot items. Internal to src/scenario/.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "biped/model/defaults.hpp"
#include "biped/model/params.hpp"

namespace biped::io::figure_model {

namespace fs = std::filesystem;

constexpr double kDefaultPhi = 0.1;
constexpr double kDefaultMu = defaults::kFriction;
constexpr double kLogClamp = 1e-12;  // |x| below this is drawn at this value on log axes

using Warn = std::function<void(const std::string&)>;

// The CSV of one controller, column-major.
struct Table {
  std::vector<std::string> names;
  std::vector<std::vector<double>> cols;  // column-major
  std::size_t rows() const { return cols.empty() ? 0 : cols[0].size(); }
  int index(const std::string& n) const {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == n) return static_cast<int>(i);
    return -1;
  }
  bool has(const std::string& n) const { return index(n) >= 0; }
  // Present with at least one finite value: gnuplot fails on a plot with no point
  // to draw (a run that diverged at once records NaN).
  bool usable(const std::string& n) const {
    if (!has(n)) return false;
    const auto& c = col(n);
    return std::any_of(c.begin(), c.end(), [](double v) { return std::isfinite(v); });
  }
  const std::vector<double>& col(const std::string& n) const { return cols.at(static_cast<std::size_t>(index(n))); }
};

struct Ctrl {
  std::string name, kind, status, label;
  std::string csv_rel;  // path of the CSV as seen from the figures directory
  Table table;
  double phi = kDefaultPhi;
  std::vector<double> corr;  // observer_correlation from summary.json (may be empty)
  nlohmann::json per_trial;  // summary.json's per_trial (an array with trials > 1, else null)
  std::string color, dash;
  double lw = 2.0;
  int col(const std::string& n) const { return table.index(n) + 1; }  // gnuplot's 1-based column
};

struct Run {
  fs::path dir;
  std::vector<Ctrl> ctrls;
  double mu = kDefaultMu;
  ModelParams model = ModelParams::paper();  // the nominal robot, from scenario.resolved.yaml when there is one
  std::vector<const Ctrl*> of_kind(const std::string& k) const {
    std::vector<const Ctrl*> v;
    for (const auto& c : ctrls)
      if (c.kind == k) v.push_back(&c);
    return v;
  }
};

struct Panel {
  std::string title, xlabel = "t [s]", ylabel;
  bool logy = false;
  double log_floor = kLogClamp;
  std::string yrange;              // "[lo:hi]"; empty: autoscale
  std::vector<std::string> setup;  // further gnuplot commands before the plot (fixed text or gq literals)
  // A panel after the first: its own key's placement, e.g. "bottom right" (empty:
  // none; the first panel's titled items are the figure's shared key).
  std::string key;
  std::vector<std::string> items;  // plot items
};

struct Figure {
  std::string name, title, what;
  int rows = 1, cols = 1;
  double xmin = 0, xmax = 1;
  int key_entries = 0;  // entries of the shared key (panel 1's titled items), for its layout
  int key_chars = 0;    // longest entry (bytes of markup; an estimate of its width)
  double left = 0.095;  // left margin (screen fraction): room for the y tic labels and label
  std::vector<Panel> panels;
  // Files the figure's items read besides the run's CSVs, written beside the
  // script: {file name, content}.
  std::vector<std::pair<std::string, std::string>> data;
};

extern const char* const kJointName[5];

// A string literal for a script (gnuplot::quote: nothing in it runs).
std::string gq(const std::string& s);
// Text from data shown in enhanced-text mode, its markup characters escaped.
std::string enh(const std::string& s);
// s with every character but [A-Za-z0-9._-] replaced by '_'.
std::string file_safe(const std::string& s);
bool has_cols(const Ctrl& c, std::initializer_list<std::string> names);
std::vector<const Ctrl*> with_cols(const Run& run, const std::vector<const Ctrl*>& cs,
                                   std::initializer_list<std::string> names);
std::string style_of(const Ctrl& c);
// f.xmin, f.xmax: the time span of the controllers' CSVs.
void set_xrange(Figure& f, const std::vector<const Ctrl*>& cs);
// Lower end of a log axis for the |values| of `series`.
double log_floor(const std::vector<std::vector<double>>& series);
// "NaN with lines STYLE title TITLE": a legend entry that draws nothing.
std::string key_only(const std::string& style_str, const std::string& title);

// s without leading and trailing blanks.
std::string trim(const std::string& s);
// The run in dir (figure_run.cpp): every controller's CSV, the summary, the nominal robot.
Run load_run(const std::filesystem::path& dir, const Warn& warn);
// Every figure of a run (figures.cpp); figure_scripts.cpp writes them as scripts.
std::vector<Figure> build_figures(const Run& run);

// The paper's figures in its form and the learning curve (paper_figures.cpp).
std::vector<Figure> paper_figures(const Run& run);

}  // namespace biped::io::figure_model
