#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <thread>
#include <fmt/format.h>
#include <sstream>

#include "commands.hpp"

namespace biped::cli {

std::vector<double> parse_doubles(const std::string& option, const std::string& text, std::size_t expected) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    while (used < item.size() && std::isspace(static_cast<unsigned char>(item[used]))) ++used;
    if (used == 0 || used != item.size() || !std::isfinite(v))
      throw std::invalid_argument(fmt::format("{}: '{}' is not a finite number (in '{}')", option, item, text));
    out.push_back(v);
  }
  if (out.size() != expected)
    throw std::invalid_argument(
        fmt::format("{}: expected {} comma-separated numbers, got {} in '{}'", option, expected, out.size(), text));
  return out;
}

// A non-negative integer option: plain digits only (no sign, no spaces), in lo..hi.
std::uint64_t parse_count(const std::string& option, const std::string& text, std::uint64_t lo, std::uint64_t hi) {
  errno = 0;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
  if (text.empty() || text.size() > 20 || text.find_first_not_of("0123456789") != std::string::npos ||
      errno == ERANGE || v < lo || v > hi)
    throw std::invalid_argument(
        fmt::format("{}: must be an integer in {}..{} (digits only), got '{}'", option, lo, hi, text));
  return v;
}

unsigned thread_count(const std::string& text) {
  if (!text.empty()) return static_cast<unsigned>(parse_count("--threads", text, 1, kMaxThreads));
  return static_cast<unsigned>(std::clamp<std::uint64_t>(std::thread::hardware_concurrency(), 1, kMaxThreads));
}

}  // namespace biped::cli
