#include "biped/io/gnuplot.hpp"

#include <fmt/format.h>

#include <cstring>
#include <stdexcept>

#include "biped/io/output.hpp"
#include "biped/io/process.hpp"

namespace biped::io::gnuplot {

namespace {
bool is_control(char c) {
  const auto u = static_cast<unsigned char>(c);
  return u < 0x20 || u == 0x7f;
}
}  // namespace

std::string quote(std::string_view s) {
  std::string o = "\"";
  for (const char c : s) {
    if (c == '"')
      o += "\\\"";
    else if (c == '\\')
      o += "\\\\";
    else if (c == '`' || c == '@' || (is_control(c) && c != '\0'))
      o += fmt::format("\\{:03o}", static_cast<unsigned char>(c));
    else if (c == '\0')
      o += ' ';
    else
      o += c;
  }
  return o + "\"";
}

std::string comment(std::string_view s) {
  std::string o;
  for (const char c : s) o += is_control(c) ? ' ' : c;
  if (!o.empty() && o.back() == '\\') o += ' ';
  return o;
}

std::string enhanced_literal(std::string_view s) {
  std::string o;
  for (const char c : s) {
    if (std::strchr("_^{}@&~\\", c) && c != '\0') o += '\\';
    o += c;
  }
  return o;
}

bool available(const std::string& exe) { return !find_executable(exe).empty(); }

Run run_script(const std::filesystem::path& dir, const std::string& script, const std::vector<std::string>& extra_args,
               const std::string& exe) {
  if (!available(exe)) throw std::runtime_error(kMissing);
  std::vector<std::string> argv{exe};
  argv.insert(argv.end(), extra_args.begin(), extra_args.end());
  // "./" so a script name can never be read as an option.
  argv.push_back(script.find('/') == std::string::npos ? "./" + script : script);
  const ProcessResult r = run_process(argv, dir);
  return {r.exit_code, r.output};
}

std::filesystem::path render(const std::filesystem::path& dir, const std::string& script, const std::string& png) {
  if (!available())
    throw std::runtime_error(std::string(kMissing) + "; the script is in " + display_path(dir / script));
  const Run run = run_script(dir, script);
  if (!run.ok())
    throw std::runtime_error("gnuplot failed on " + display_path(dir / script) + " (exit status " +
                             std::to_string(run.exit_code) + ")" + (run.output.empty() ? "" : ":\n" + run.output));
  return dir / png;
}

}  // namespace biped::io::gnuplot
