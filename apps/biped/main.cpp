// biped: simulate and control a planar 5-link biped (see README.md).
#include <exception>
#include <iostream>

#include "biped/campaign/campaign.hpp"
#include "commands.hpp"

int main(int argc, char** argv) {
  using namespace biped::cli;
  // Every run allocates and frees its recorded trajectory and reference table
  // (~0.3 MB each): keep them in the heap instead of mmap/munmap per run
  // (otherwise page faults cost ~2 ms of the paper experiment's ~5 ms).
  biped::campaign::keep_buffers_in_heap();
  CLI::App app{"biped: planar 5-link biped simulation and robust control (hybrid WNN sliding mode vs CTC)"};
  app.require_subcommand(0, 1);
  std::vector<Command> commands;
  commands.push_back(register_model(app));
  commands.push_back(register_gait(app));
  commands.push_back(register_reproduce(app));
  commands.push_back(register_run(app));
  commands.push_back(register_validate(app));
  commands.push_back(register_plot(app));
  commands.push_back(register_walk(app));
  commands.push_back(register_gait_analysis(app));
  commands.push_back(register_animate(app));
  commands.push_back(register_mc(app));
  commands.push_back(register_mc_merge(app));
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "biped: " << e.what() << "\n";
    return kExitBadInput;
  }
  try {
    for (auto& c : commands)
      if (c.app->parsed()) return c.action();
    // No subcommand: the paper's experiment.
    return run_reproduce("continuous", "", false, true);
  } catch (const std::invalid_argument& e) {
    std::cerr << "biped: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "biped: error: " << e.what() << "\n";
    return kExitRunFailed;
  }
}
