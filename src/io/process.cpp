#include "biped/io/process.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "biped/io/output.hpp"

extern char** environ;

namespace biped::io {

namespace fs = std::filesystem;

namespace {
bool is_executable(const fs::path& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(p.c_str(), X_OK) == 0;
}

// Closes its descriptors on every path out of run_process.
struct Fds {
  int fd[2] = {-1, -1};
  ~Fds() {
    for (int f : fd)
      if (f >= 0) ::close(f);
  }
};
}  // namespace

fs::path find_executable(const std::string& exe) {
  if (exe.empty()) return {};
  if (exe.find('/') != std::string::npos) return is_executable(exe) ? fs::path(exe) : fs::path();
  const char* path = std::getenv("PATH");
  std::stringstream ss(path ? path : "/usr/local/bin:/usr/bin:/bin");
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    const fs::path p = fs::path(dir.empty() ? "." : dir) / exe;
    if (is_executable(p)) return p;
  }
  return {};
}

ProcessResult run_process(const std::vector<std::string>& argv, const fs::path& cwd) {
  ProcessOptions opt;
  opt.cwd = cwd;
  return run_process(argv, opt);
}

ProcessResult run_process(const std::vector<std::string>& argv, const ProcessOptions& opt) {
  const fs::path& cwd = opt.cwd;
  if (argv.empty()) throw std::runtime_error("run_process: no program");
  fs::path exe = find_executable(argv[0]);
  if (exe.empty())
    throw std::runtime_error(
        fmt::format("{}: {}", display_path(argv[0]),
                    argv[0].find('/') == std::string::npos ? "not found on PATH" : "not an executable file"));
  // Absolute: the spawn changes to `cwd` before it executes the program.
  exe = fs::absolute(exe);
  Fds pipe_fds;
  if (::pipe2(pipe_fds.fd, O_CLOEXEC) != 0)
    throw std::runtime_error(fmt::format("cannot start {}: pipe: {}", argv[0], std::strerror(errno)));

  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  struct Guard {
    posix_spawn_file_actions_t* f;
    ~Guard() { posix_spawn_file_actions_destroy(f); }
  } guard{&fa};
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  if (opt.stdout_path.empty())
    posix_spawn_file_actions_adddup2(&fa, pipe_fds.fd[1], 1);
  else
    posix_spawn_file_actions_addopen(&fa, 1, opt.stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, pipe_fds.fd[1], 2);
  if (!cwd.empty()) posix_spawn_file_actions_addchdir_np(&fa, cwd.c_str());

  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int rc = ::posix_spawn(&pid, exe.c_str(), &fa, nullptr, args.data(), environ);
  if (rc != 0)
    throw std::runtime_error(fmt::format("cannot start {} in {}: {}", display_path(exe),
                                         display_path(cwd.empty() ? fs::path(".") : cwd), std::strerror(rc)));
  ::close(pipe_fds.fd[1]);
  pipe_fds.fd[1] = -1;

  ProcessResult r;
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(pipe_fds.fd[0], buf, sizeof buf);
    if (n > 0) {
      r.output.append(buf, static_cast<std::size_t>(n));
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    break;
  }
  int st = 0;
  while (::waitpid(pid, &st, 0) < 0) {
    if (errno != EINTR) return r;
  }
  if (WIFEXITED(st))
    r.exit_code = WEXITSTATUS(st);
  else if (WIFSIGNALED(st))
    r.exit_code = 128 + WTERMSIG(st);
  return r;
}

}  // namespace biped::io
