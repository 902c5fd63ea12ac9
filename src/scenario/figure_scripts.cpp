// The figures as gnuplot scripts (one per figure, beside the run in figures/)
// and their rendering to PNG/SVG: write_figure_scripts, render_figures.
#include "biped/scenario/figures.hpp"

#include "figure_model.hpp"

#include "biped/control/registry.hpp"
#include "biped/io/gnuplot.hpp"
#include "biped/io/output.hpp"
#include "biped/model/defaults.hpp"
#include "biped/scenario/scenario_yaml.hpp"

#include <fmt/format.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <yaml-cpp/yaml.h>

namespace biped::io {

namespace fs = std::filesystem;

namespace figure_model {

std::string formats_word(FigureFormat f) {
  switch (f) {
    case FigureFormat::Png: return "png";
    case FigureFormat::Svg: return "svg";
    case FigureFormat::Both: return "png svg";
  }
  return "png svg";
}

std::string script_text(const Figure& f, const Run& run, const FigureOptions& opt) {
  std::string s;
  auto out = [&](const std::string& line) { s += line + "\n"; };
  out(fmt::format("# {}: {}", f.name, gnuplot::comment(f.what)));
  out(fmt::format("# Written by biped from the run in {}; edit and redraw from this directory:",
                  gnuplot::comment(run.dir.string())));
  out(fmt::format("#   gnuplot {}.gp                        (PNG and SVG)", f.name));
  out(fmt::format("#   gnuplot -e 'formats=\"svg\"' {}.gp     (one format)", f.name));
  out("set encoding utf8");
  out(fmt::format("if (!exists('formats')) formats = {}", gq(formats_word(opt.format))));
  out(fmt::format("eps = {:g}  # |x| below eps is drawn at eps on log axes", kLogClamp));
  out("absc(x) = (x == x) ? (abs(x) > eps ? abs(x) : eps) : NaN");
  out("do for [fmt in formats] {");
  out("reset");
  out("if (fmt eq \"png\") {");
  out(fmt::format("  set terminal pngcairo size {},{} enhanced font \"Sans,{}\"", opt.width_px, opt.height_px,
                  opt.font_size));
  out(fmt::format("  set output {}", gq(f.name + ".png")));
  out("} else { if (fmt eq \"svg\") {");
  out(fmt::format("  set terminal svg size {},{} dynamic enhanced font \"Sans,{}\" background rgb \"white\"",
                  opt.width_px, opt.height_px, opt.font_size));
  out(fmt::format("  set output {}", gq(f.name + ".svg")));
  out("} else {");
  out("  print \"unknown format \".fmt.\" (use png or svg)\"");
  out("  continue");
  out("} }");
  out("set datafile separator comma");
  out("set grid lc rgb \"#dddddd\" lw 1");
  out("set border lw 1.2");
  out("set samples 200");
  out(fmt::format("set xrange [{:.17g}:{:.17g}]", f.xmin, f.xmax));
  out("set tics font \",11\"");

  // Layout (screen fractions): the figure title, under it the legend shared by
  // all panels (panel 1's titled items), then the panels with their own titles.
  // Entries per legend row: as many as fit across one panel, as gnuplot requires
  // (gnuplot reckons ~9 px per character at 12 pt, plus the line sample).
  const double left = f.left, right = 0.975, bottom = f.rows > 1 ? 0.075 : 0.1;
  const double hspace = 0.095;
  const double panel_px = opt.width_px * (right - left - hspace * (f.cols - 1)) / f.cols;
  const double entry_px = 9.0 * f.key_chars * opt.font_size / 13.0 + 70.0;
  const int per_row = std::clamp(static_cast<int>(panel_px / entry_px), 1, 4);
  const int key_rows = std::max(1, (f.key_entries + per_row - 1) / per_row);
  const bool panel_titles = !f.panels.empty() && !f.panels.front().title.empty();
  const double key_top = 0.925;
  const double key_h = 0.034 * key_rows + 0.016;
  const double top = key_top - key_h - (panel_titles ? 0.065 : 0.025);
  const double vspace = panel_titles ? 0.15 : 0.11;
  s += fmt::format(
      "set multiplot layout {},{} title {} font \",16\" margins {:.3f},{:.3f},{:.3f},{:.3f} spacing {:.3f},{:.3f}\n",
      f.rows, f.cols, gq(f.title), left, right, bottom, top, hspace, vspace);
  for (std::size_t i = 0; i < f.panels.size(); ++i) {
    const Panel& p = f.panels[i];
    out(fmt::format("# --- panel {}", i + 1));
    out("unset logscale y; set yrange [*:*]; set format y \"% h\"");
    out(p.title.empty() ? "unset title" : fmt::format("set title {} font \",13\"", gq(p.title)));
    out(fmt::format("set xlabel {}", gq(p.xlabel)));
    out(fmt::format("set ylabel {}", gq(p.ylabel)));
    if (!p.yrange.empty()) out("set yrange " + p.yrange);
    for (const auto& line : p.setup) out(line);
    if (p.logy) {
      out("set logscale y");
      out("set format y \"10^{%L}\"");
      out(fmt::format("set yrange [{:g}:*]", p.log_floor));
    }
    if (i == 0)
      out(
          fmt::format("set key at screen 0.5,{:.3f} center top horizontal maxcols {} reverse Left samplen 4 "
                      "spacing 1.1 width 1 box lc rgb \"#bbbbbb\" font \",12\"",
                      key_top, per_row));
    else if (!p.key.empty())
      out(fmt::format(
          "set key {} horizontal maxcols 2 samplen 3 spacing 1.0 box lc rgb \"#bbbbbb\" opaque font \",11\"", p.key));
    else
      out("unset key");
    std::string plot = "plot \\\n";
    for (std::size_t k = 0; k < p.items.size(); ++k)
      plot += "  " + p.items[k] + (k + 1 < p.items.size() ? ", \\\n" : "\n");
    s += plot;
  }
  out("unset multiplot");
  out("unset output");
  out("}");
  return s;
}

Warn default_warn(const FigureOptions& opt) {
  if (opt.warn) return opt.warn;
  return [](const std::string& m) { std::cerr << "biped: warning: " << m << "\n"; };
}

struct Planned {
  fs::path script;
  std::string name;
};

std::vector<Planned> write_scripts(const fs::path& run_dir, const FigureOptions& opt, const Warn& warn) {
  const Run run = load_run(run_dir, warn);
  const auto figs = build_figures(run);
  const fs::path dir = run_dir / "figures";
  // The figures of this run replace every figure biped drew here before (a
  // rerun with fewer controllers leaves none of the old ones).
  std::vector<std::string> files;
  for (const auto& f : figs) {
    for (const char* e : {".gp", ".png", ".svg"}) files.push_back("figures/" + f.name + e);
    for (const auto& d : f.data) files.push_back("figures/" + d.first);
  }
  record_outputs(run_dir, files, "figures/");
  prepare_output_dir(dir);
  std::vector<Planned> out;
  for (const auto& f : figs) {
    for (const auto& d : f.data) write_file_atomic(dir / d.first, d.second);
    const fs::path p = dir / (f.name + ".gp");
    write_file_atomic(p, script_text(f, run, opt));
    out.push_back({p, f.name});
  }
  return out;
}

}  // namespace figure_model

using namespace figure_model;

bool gnuplot_available(const std::string& exe) { return gnuplot::available(exe); }

std::vector<fs::path> write_figure_scripts(const fs::path& run_dir, const FigureOptions& opt) {
  std::vector<fs::path> v;
  for (const auto& p : write_scripts(run_dir, opt, default_warn(opt))) v.push_back(p.script);
  return v;
}

std::vector<fs::path> render_figures(const fs::path& run_dir, const FigureOptions& opt) {
  const Warn warn = default_warn(opt);
  const auto planned = write_scripts(run_dir, opt, warn);
  if (!gnuplot::available(opt.gnuplot)) throw std::runtime_error(gnuplot::kMissing);

  std::vector<std::string> exts;
  if (opt.format != FigureFormat::Svg) exts.push_back(".png");
  if (opt.format != FigureFormat::Png) exts.push_back(".svg");
  const fs::path dir = run_dir / "figures";
  std::vector<fs::path> images;
  std::vector<std::string> failures;
  for (const auto& pl : planned) {
    for (const auto& e : exts) {
      std::error_code ec;
      fs::remove(dir / (pl.name + e), ec);  // a stale image must not pass for this run's
    }
    const gnuplot::Run r = gnuplot::run_script(dir, pl.script.filename().string(),
                                               {"-e", "formats=" + gq(formats_word(opt.format))}, opt.gnuplot);
    const std::string output = trim(r.output);
    std::vector<std::string> missing;
    for (const auto& e : exts) {
      const fs::path img = dir / (pl.name + e);
      std::error_code ec;
      if (fs::exists(img) && fs::file_size(img, ec) > 0)
        images.push_back(img);
      else
        missing.push_back(img.filename().string());
    }
    if (!r.ok() || !missing.empty()) {
      std::string msg = fmt::format("gnuplot failed on {} (exit status {})", display_path(pl.script), r.exit_code);
      if (!missing.empty()) {
        msg += "; not written:";
        for (const auto& m : missing) msg += " " + m;
      }
      if (!output.empty()) msg += ":\n" + output;
      warn(msg);
      failures.push_back(pl.script.filename().string());
    } else if (!output.empty()) {
      warn(fmt::format("gnuplot on {}: {}", display_path(pl.script), output));
    }
  }
  if (!failures.empty()) {
    std::string msg = fmt::format("gnuplot failed on {} of {} figure scripts in {}:", failures.size(), planned.size(),
                                  display_path(dir));
    for (const auto& f : failures) msg += " " + f;
    throw std::runtime_error(msg);
  }
  return images;
}

}  // namespace biped::io
