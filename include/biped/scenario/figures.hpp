#pragma once
// Figures of a finished run (the paper's Figs. 5-7 and diagnostics), drawn by
// gnuplot from the files `biped reproduce` / `biped run` write: summary.json
// (controller names and kinds) and one <controller>.csv per controller.
//
// render_figures() writes one gnuplot script per figure into RUN_DIR/figures/
// (kept, so a figure can be edited and redrawn: `cd RUN_DIR/figures && gnuplot
// fig5_tracking.gp`, or `gnuplot -e 'formats="svg"' fig5_tracking.gp`), then runs
// gnuplot on each and returns the image files written (PNG and/or SVG).
//
// Figures (a figure without data, e.g. no hybrid controller, is skipped):
//   fig5_tracking          q1..q4 vs t: reference, hybrid SMC, CTC, SMC (paper Fig. 5)
//   fig6_abs_error_hybrid  |e1..e4| of the hybrid SMC, log scale (paper Fig. 6)
//   fig7_abs_error_ctc     |e1..e4| of CTC, log scale (paper Fig. 7)
//   errors_all             per-joint |e| of every controller, log scale
//   torques                u1..u4 of every controller
//   sliding                s1..s4 of the SMC-family controllers with the boundary layer ±Phi
//   observer               WNN estimate Upsilon_hat vs true Upsilon, per hybrid controller
//   ground_reaction        stance-foot F_y and F_x with the friction cone ±mu F_y
//   wnn_weights            Frobenius norm of the WNN weights of the hybrid controllers
// and the paper's figures in the paper's form (src/scenario/paper_figures.cpp),
// each with the numbers it draws in <name>.dat beside its script:
//   fig4_stick_diagram     the robot at 9 evenly spaced instants of the reference step
//                          (equal scales), and the swing-foot path with its height magnified
//   fig6_paper_form        sum_l |e_l| of the hybrid SMC (classical SMC beside it), linear axis
//   fig7_paper_form        sum_l |e_l| of CTC and the hybrid SMC, linear axis; a second
//                          panel zooms the y axis to the hybrid's scale when the peaks
//                          differ more than 20x
//   learning_curve         (trials > 1) per trial: worst-joint max |e| and RMS e (log
//                          scale), corr(Upsilon_hat_l, Upsilon_l) of the WNN controllers
// When several controllers share a kind, the single-controller figures (fig6,
// fig7, observer) are drawn once per controller; the first keeps the plain name,
// the others get a "_<controller>" suffix.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace biped::io {

enum class FigureFormat { Png, Svg, Both };
const char* to_string(FigureFormat f);
// "png", "svg" or "both".
bool figure_format_from_string(const std::string& s, FigureFormat& out);

struct FigureOptions {
  FigureFormat format = FigureFormat::Both;
  int width_px = 1200;  // PNG size; the SVG uses the same size in points
  int height_px = 800;
  int font_size = 13;
  std::string gnuplot = "gnuplot";  // executable, looked up on PATH unless it contains '/'
  // Receives non-fatal problems (a controller's CSV missing or too short, so it
  // is left out; gnuplot warnings). Empty: printed to stderr as "biped: warning: ...".
  std::function<void(const std::string&)> warn;
};

// Whether `exe` is an executable file (contains '/') or found on PATH.
bool gnuplot_available(const std::string& exe = "gnuplot");

// The gnuplot scripts that render_figures() writes (RUN_DIR/figures/*.gp); no
// gnuplot needed. Throws std::runtime_error naming the file when RUN_DIR has no
// readable summary.json, or when no controller has usable data.
std::vector<std::filesystem::path> write_figure_scripts(const std::filesystem::path& run_dir,
                                                        const FigureOptions& opt = {});

// Writes the scripts, runs gnuplot on each, returns the images written.
// Throws std::runtime_error: "gnuplot not found: install gnuplot-nox
// (scripts/install-deps.sh)" when gnuplot is missing (the scripts are still
// written), or naming the script and gnuplot's output when gnuplot fails.
std::vector<std::filesystem::path> render_figures(const std::filesystem::path& run_dir, const FigureOptions& opt = {});

}  // namespace biped::io
