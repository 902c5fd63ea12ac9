// `biped view DIR [--out FILE.html]`: one self-contained HTML page of any
// output folder (a run, a walk, a campaign, a tuning, a comparison): the robot
// animated, linked plots, tables (docs/OUTPUTS.md, "biped view").
#include <fmt/format.h>

#include <iostream>

#include "biped/io/output.hpp"
#include "biped/view/view.hpp"
#include "commands.hpp"

namespace biped::cli {

Command register_view(CLI::App& root) {
  auto* app = root.add_subcommand("view", "Write one self-contained HTML page of an output folder (DIR/view.html)");
  auto dir = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto points = std::make_shared<std::string>();
  app->add_option("dir", *dir, "an output folder of biped run, reproduce, walk, mc, tune or compare")->required();
  app->add_option("--out", *out, "the page (default DIR/view.html)");
  app->add_option("--max-points", *points, "recorded samples shown per page, shared by its controllers (default 8000)");
  return {app, [=]() {
            const std::filesystem::path d(*dir);
            const std::filesystem::path page = out->empty() ? d / "view.html" : std::filesystem::path(*out);
            view::ViewOptions o;
            if (!points->empty()) o.max_points = parse_count("--max-points", *points, 100, 10000000);
            const std::size_t bytes = view::write_view(d, page, o);
            std::cout << fmt::format("wrote {} ({:.2f} MB)\n", io::display_path(page),
                                     static_cast<double>(bytes) / 1e6);
            return kExitOk;
          }};
}

}  // namespace biped::cli
