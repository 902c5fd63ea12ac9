#pragma once
// Everything biped hands to gnuplot goes through here: the one runner (an
// argument vector, never a shell; the script runs in its own folder so the
// scripts name their data by relative paths that biped chose), and the
// escaping of every string written into a script.
//
// Why double quotes with escapes: gnuplot substitutes `...` (runs a shell
// command) on the raw line, in double-quoted strings too, before it reads the
// escapes; written as the octal escape \140 a backquote never reaches that step
// (nor @, a macro, as \100; nor a newline, which would end the command, as
// \012). Single quotes need no escape for `, but their only escape, '' for a
// quote, fails in gnuplot 5.4 at the start of a string and after another ''
// (a name "'x" broke its figure). Comments cannot escape: control characters
// become spaces there, and a comment never ends in a backslash (which would
// continue it over the next line of the script).
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace biped::io::gnuplot {

inline constexpr const char* kMissing = "gnuplot not found: install gnuplot-nox (scripts/install-deps.sh)";

// A gnuplot string literal (double-quoted) that reads back as s, byte for
// byte (a file name with a newline still names that file), and runs nothing.
std::string quote(std::string_view s);
// s for the text of a `# ...` comment line.
std::string comment(std::string_view s);
// s with gnuplot's enhanced-text markup (_ ^ { } @ & ~ \) escaped, to be passed
// to quote(): "hybrid_smc" is drawn with its underscore, not a subscript.
std::string enhanced_literal(std::string_view s);

// Whether the gnuplot executable (a name on PATH, or a path) can be run.
bool available(const std::string& exe = "gnuplot");

struct Run {
  int exit_code = -1;
  std::string output;  // what gnuplot printed (warnings, errors)
  bool ok() const { return exit_code == 0; }
};

// gnuplot [extra_args...] ./SCRIPT in the folder `dir`. Throws
// std::runtime_error(kMissing) when gnuplot is not installed.
Run run_script(const std::filesystem::path& dir, const std::string& script,
               const std::vector<std::string>& extra_args = {}, const std::string& exe = "gnuplot");

// Runs DIR/SCRIPT (already written) that draws DIR/PNG and returns DIR/PNG.
// Throws std::runtime_error naming the script when gnuplot is missing (the
// script is kept) or fails (with what it printed).
std::filesystem::path render(const std::filesystem::path& dir, const std::string& script, const std::string& png);

}  // namespace biped::io::gnuplot
