// `biped animate DIR`: the walking stick figure from DIR/run.csv as an animated
// GIF (gnuplot), a single PNG frame, and a PNG of the limit cycle (stance-ankle
// angle vs velocity). Drawing only: the run itself comes from `biped walk --out DIR`.
#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "biped/io/gnuplot.hpp"
#include "biped/io/output.hpp"
#include "biped/io/output_folder.hpp"
#include "commands.hpp"

namespace biped::cli {
namespace {

struct Csv {
  std::map<std::string, int> col;
  std::vector<std::vector<double>> rows;
  double at(std::size_t r, const std::string& name) const { return rows[r][static_cast<std::size_t>(col.at(name))]; }
};

const char* const kNeeded[] = {
    "t",     "step",  "q0",          "dq0",         "stance_foot_x", "stance_foot_y", "stance_knee_x", "stance_knee_y",
    "hip_x", "hip_y", "torso_top_x", "torso_top_y", "swing_knee_x",  "swing_knee_y",  "swing_foot_x",  "swing_foot_y"};

// A full-cell number: "1.5" yes, "1.5x", "" no.
bool parse_number(const std::string& cell, double& v) {
  char* end = nullptr;
  v = std::strtod(cell.c_str(), &end);
  return !cell.empty() && end == cell.c_str() + cell.size();
}

std::vector<std::string> split_csv_line(std::string line) {
  if (!line.empty() && line.back() == '\r') line.pop_back();
  std::vector<std::string> cells;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

// run.csv of `biped walk --out`, checked: every needed column, every row
// complete and finite in those columns, t never going back (an impact repeats
// its time: before and after). Throws std::invalid_argument naming FILE:LINE
// and the column: the frames are indexed from these rows.
Csv read_csv(const std::filesystem::path& p) {
  const std::string where = io::display_path(p);
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::invalid_argument(fmt::format("{}: cannot open (run `biped walk FILE --out DIR` first)", where));
  Csv c;
  std::string line;
  if (!std::getline(in, line)) throw std::invalid_argument(fmt::format("{}: empty file (no header)", where));
  const auto header = split_csv_line(line);
  for (std::size_t i = 0; i < header.size(); ++i) c.col.emplace(header[i], static_cast<int>(i));
  for (const char* need : kNeeded)
    if (!c.col.count(need)) throw std::invalid_argument(fmt::format("{}: missing column '{}'", where, need));
  for (std::size_t lineno = 2; std::getline(in, line); ++lineno) {
    if (line.empty() || line == "\r") continue;
    const auto cells = split_csv_line(line);
    if (cells.size() != header.size())
      throw std::invalid_argument(fmt::format("{}:{}: {} fields, the header has {} (truncated file?)", where, lineno,
                                              cells.size(), header.size()));
    std::vector<double> row(cells.size(), std::nan(""));
    for (std::size_t i = 0; i < cells.size(); ++i) parse_number(cells[i], row[i]);
    for (const char* need : kNeeded) {
      const auto i = static_cast<std::size_t>(c.col.at(need));
      if (!parse_number(cells[i], row[i]) || !std::isfinite(row[i]))
        throw std::invalid_argument(
            fmt::format("{}:{}: column '{}' must be a finite number, got '{}'", where, lineno, need, cells[i]));
    }
    const double t = row[static_cast<std::size_t>(c.col.at("t"))];
    if (!c.rows.empty() && t < c.at(c.rows.size() - 1, "t"))
      throw std::invalid_argument(fmt::format("{}:{}: column 't' goes back in time: {} after {}", where, lineno,
                                              cells[static_cast<std::size_t>(c.col.at("t"))],
                                              c.at(c.rows.size() - 1, "t")));
    c.rows.push_back(std::move(row));
  }
  if (c.rows.empty()) throw std::invalid_argument(fmt::format("{}: no samples (only the header)", where));
  return c;
}

std::string figure(const Csv& c, std::size_t r) {
  auto pt = [&](const char* name) {
    return fmt::format("{:.5f} {:.5f}\n", c.at(r, std::string(name) + "_x"), c.at(r, std::string(name) + "_y"));
  };
  // stance leg + torso, then the swing leg (separate polyline).
  return pt("stance_foot") + pt("stance_knee") + pt("hip") + pt("torso_top") + "\n" + pt("hip") + pt("swing_knee") +
         pt("swing_foot");
}

}  // namespace

Command register_animate(CLI::App& root) {
  auto* app = root.add_subcommand("animate", "Render DIR/run.csv as walk.gif, frame.png and limit_cycle.png (gnuplot)");
  auto dir = std::make_shared<std::string>();
  auto fps = std::make_shared<double>(25.0);
  auto max_frames = std::make_shared<int>(600);
  app->add_option("dir", *dir, "output directory of `biped walk --out`")->required();
  app->add_option("--fps", *fps, "frames per second of simulated time")->capture_default_str();
  app->add_option("--max-frames", *max_frames, "at most this many frames")->capture_default_str();
  return {app, [=]() {
            if (!(*fps > 0.0) || !std::isfinite(*fps))
              throw std::invalid_argument(fmt::format("--fps: must be a finite number > 0, got {}", *fps));
            if (*max_frames < 1)
              throw std::invalid_argument(fmt::format("--max-frames: must be >= 1, got {}", *max_frames));
            const std::filesystem::path d(*dir);
            io::require_folder_kind(d, io::FolderKind::Run, "biped animate", "animate: " + io::display_path(d));
            const Csv c = read_csv(d / "run.csv");
            io::prepare_output_dir(d);  // the drawings go beside run.csv (exit 3 when they cannot)
            io::record_outputs(d, {"anim_frames.dat", "footprints.dat", "walk.gp", "frame.gp", "limit_cycle.gp",
                                   "walk.gif", "frame.png", "limit_cycle.png"});
            // Frames at 1/fps of simulated time.
            std::vector<std::size_t> frames;
            double next = c.at(0, "t");
            for (std::size_t r = 0; r < c.rows.size(); ++r)
              if (c.at(r, "t") >= next - 1e-12) {
                frames.push_back(r);
                next += 1.0 / *fps;
              }
            if (static_cast<int>(frames.size()) > *max_frames) frames.resize(static_cast<std::size_t>(*max_frames));
            if (frames.empty()) throw std::invalid_argument(io::display_path(d / "run.csv") + ": no frame to draw");
            // Footprints: where each stance foot was, and from when.
            std::vector<std::pair<double, double>> prints;  // (x, t first planted)
            for (std::size_t r = 0; r < c.rows.size(); ++r)
              if (prints.empty() || std::abs(prints.back().first - c.at(r, "stance_foot_x")) > 1e-9)
                prints.emplace_back(c.at(r, "stance_foot_x"), c.at(r, "t"));
            std::string data;
            for (std::size_t r : frames) data += figure(c, r) + "\n\n";
            io::write_file_atomic(d / "anim_frames.dat", data);
            std::string fp;
            for (const auto& [x, t] : prints) fp += fmt::format("{:.5f} {:.5f}\n", x, t);
            io::write_file_atomic(d / "footprints.dat", fp);

            auto frame_cmd = [&](std::size_t i) {
              const std::size_t r = frames[i];
              const double xh = c.at(r, "hip_x"), t = c.at(r, "t");
              return fmt::format(
                  "set xrange [{:.4f}:{:.4f}]; set label 1 't = {:.2f} s   step {}' at graph 0.03, graph 0.92; "
                  "plot 0 w l lc rgb '#606060' lw 2 notitle, "
                  "'footprints.dat' u 1:($2 <= {:.6f} ? 0 : 1/0) w p pt 5 ps 1.2 lc rgb '#b03030' notitle, "
                  "'anim_frames.dat' index {} w lp lw 4 pt 7 ps 0.8 lc rgb '#2050a0' notitle\n",
                  xh - 0.8, xh + 0.8, t, static_cast<int>(c.at(r, "step")), t, i);
            };
            std::string sc =
                "set size ratio -1\nset yrange [-0.05:1.2]\nset grid\nunset key\nset xlabel 'x (m)'\n"
                "set ylabel 'y (m)'\n";
            std::string gif =
                sc + fmt::format("set terminal gif animate delay {} size 640,480\nset output 'walk.gif'\n",
                                 std::max(1, static_cast<int>(std::lround(100.0 / *fps))));
            for (std::size_t i = 0; i < frames.size(); ++i) gif += frame_cmd(i);
            gif += "unset output\n";
            std::string png = sc + "set terminal png size 640,480\nset output 'frame.png'\n" +
                              frame_cmd(frames.size() / 2) + "unset output\n";
            std::string lc =
                "set terminal png size 640,480\nset output 'limit_cycle.png'\nset datafile separator ','\n"
                "set xlabel 'stance ankle angle q0 = theta1 (rad)'\nset ylabel 'dq0 (rad/s)'\nset grid\n"
                "set title 'limit cycle: stance ankle over all steps'\n" +
                fmt::format("plot 'run.csv' u {}:{} w l lw 1 lc rgb '#2050a0' notitle\n", c.col.at("q0") + 1,
                            c.col.at("dq0") + 1) +
                "unset output\n";
            io::write_file_atomic(d / "walk.gp", gif);
            io::write_file_atomic(d / "frame.gp", png);
            io::write_file_atomic(d / "limit_cycle.gp", lc);
            for (const char* s : {"frame.gp", "limit_cycle.gp", "walk.gp"}) {
              const io::gnuplot::Run r = io::gnuplot::run_script(d, s);
              if (!r.ok()) {
                std::cerr << "biped animate: gnuplot failed on " << io::display_path(d / s) << " (exit status "
                          << r.exit_code << ")" << (r.output.empty() ? "" : ":\n" + r.output) << "\n";
                return kExitRunFailed;
              }
            }
            std::cout << fmt::format("{} frames; wrote {}, {}, {}\n", frames.size(), io::display_path(d / "walk.gif"),
                                     io::display_path(d / "frame.png"), io::display_path(d / "limit_cycle.png"));
            return kExitOk;
          }};
}

}  // namespace biped::cli
