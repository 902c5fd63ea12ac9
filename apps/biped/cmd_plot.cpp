// `biped plot DIR`: (re)draw the figures of a finished run with gnuplot.
#include <filesystem>
#include <iostream>

#include "biped/scenario/figures.hpp"
#include "biped/io/output.hpp"
#include "biped/io/output_folder.hpp"
#include "commands.hpp"

namespace biped::cli {

namespace {
struct PlotOpts {
  std::string dir;
  std::string format = "both";
};

void print_figure_list(const std::filesystem::path& dir, const std::vector<std::filesystem::path>& files) {
  std::cout << "wrote " << files.size() << " figure files to " << io::display_path(dir / "figures" / "")
            << " (gnuplot scripts *.gp beside them)\n";
  for (const auto& f : files) std::cout << "  " << io::display_path(f) << "\n";
}
}  // namespace

bool render_figures_cli(const std::filesystem::path& dir, bool print_list) {
  try {
    const auto files = io::render_figures(dir, {});
    if (print_list)
      print_figure_list(dir, files);
    else
      std::cerr << "biped: " << files.size() << " figures in " << io::display_path(dir / "figures" / "") << "\n";
    return true;
  } catch (const io::OutputError&) {
    throw;
  } catch (const std::exception& e) {
    // Without gnuplot the run's data is complete and says so; a figure gnuplot failed on is a failure.
    const bool missing = !io::gnuplot_available();
    std::cerr << "biped: " << (missing ? "warning: " : "") << "figures not drawn: " << e.what() << "\n";
    return missing;
  }
}

Command register_plot(CLI::App& root) {
  auto* app =
      root.add_subcommand("plot", "Draw the figures of a finished run (DIR/figures/*.png, *.svg, *.gp) with gnuplot");
  auto o = std::make_shared<PlotOpts>();
  app->add_option("DIR", o->dir, "run directory (holds summary.json and the controllers' CSVs)")->required();
  app->add_option("--format", o->format, "png, svg or both")
      ->check(CLI::IsMember({"png", "svg", "both"}))
      ->capture_default_str();
  return {app, [o]() {
            namespace fs = std::filesystem;
            if (!fs::is_directory(o->dir)) {
              std::cerr << "biped: plot: " << io::display_path(o->dir) << ": no such directory\n";
              return kExitBadInput;
            }
            // Another command's folder (a campaign's, a tuning's) is named, not misread (exit 2).
            io::require_folder_kind(o->dir, io::FolderKind::Run, "biped plot", "plot: " + io::display_path(o->dir));
            if (!fs::exists(fs::path(o->dir) / "summary.json")) {
              std::cerr << "biped: plot: " << io::display_path(fs::path(o->dir) / "summary.json") << ": not found (is "
                        << io::display_path(o->dir) << " a finished run?)\n";
              return kExitBadInput;
            }
            io::FigureOptions opt;
            if (!io::figure_format_from_string(o->format, opt.format)) {
              std::cerr << "biped: plot: --format: must be png, svg or both, got '" << o->format << "'\n";
              return kExitBadInput;
            }
            try {
              const auto files = io::render_figures(o->dir, opt);
              print_figure_list(o->dir, files);
            } catch (const io::OutputError&) {
              throw;  // exit 3
            } catch (const std::exception& e) {
              std::cerr << "biped: plot: " << e.what() << "\n";
              return kExitRunFailed;
            }
            return kExitOk;
          }};
}

}  // namespace biped::cli
