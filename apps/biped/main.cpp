// biped: simulate and control a planar 5-link biped (see README.md).
#include <csignal>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>

#include "biped/campaign/campaign.hpp"
#include "biped/io/output.hpp"
#include "commands.hpp"

namespace {
// Whatever a command printed must have reached stdout: a full disk or a closed
// pipe behind `--json > file` is an output error, not a success.
int check_stdout(int code) {
  std::cout.flush();
  const bool ok = static_cast<bool>(std::cout) && std::fflush(stdout) == 0 && !std::ferror(stdout);
  if (ok) return code;
  std::cerr << "biped: error: stdout: cannot write (" << std::strerror(errno ? errno : EIO) << ")\n";
  return code == biped::cli::kExitOk ? biped::cli::kExitOutputError : code;
}
}  // namespace

int main(int argc, char** argv) {
  using namespace biped::cli;
  // A file-size limit (ulimit -f) makes write() fail with EFBIG, reported with
  // the path, instead of killing the process half-way through a file.
  std::signal(SIGXFSZ, SIG_IGN);
  // Every run allocates and frees its recorded trajectory and reference table
  // (~0.3 MB each): keep them in the heap instead of mmap/munmap per run.
  biped::campaign::keep_buffers_in_heap();
  CLI::App app{"biped: planar 5-link biped simulation and robust control (hybrid WNN sliding mode vs CTC)"};
  app.require_subcommand(0, 1);
  bool version = false;
  app.add_flag("--version", version, "print the version, git revision, build type, compiler and vector path");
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
  commands.push_back(register_schema(app));
  commands.push_back(register_compare(app));
  commands.push_back(register_tune(app));
  commands.push_back(register_view(app));
  commands.push_back(register_design(app));
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return check_stdout(app.exit(e));
  } catch (const CLI::CallForAllHelp& e) {
    return check_stdout(app.exit(e));
  } catch (const CLI::ParseError& e) {
    std::cerr << "biped: " << e.what() << "\n";
    return kExitBadInput;
  }
  try {
    if (version) return check_stdout(print_version());
    for (auto& c : commands)
      if (c.app->parsed()) return check_stdout(c.action());
    // No subcommand: the paper's experiment.
    return check_stdout(run_reproduce("continuous", "", false, true));
  } catch (const biped::io::OutputError& e) {
    std::cerr << "biped: error: " << e.what() << "\n";
    return kExitOutputError;
  } catch (const std::invalid_argument& e) {
    std::cerr << "biped: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::bad_alloc&) {
    std::cerr << "biped: error: out of memory\n";
    return kExitRunFailed;
  } catch (const std::exception& e) {
    std::cerr << "biped: error: " << e.what() << "\n";
    return kExitRunFailed;
  }
}
