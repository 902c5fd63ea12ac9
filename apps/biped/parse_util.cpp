#include <cmath>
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

}  // namespace biped::cli
