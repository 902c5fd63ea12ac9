#pragma once
// Portable random streams: std::mt19937_64 (fully specified by the standard)
// seeded through splitmix64 from two 64-bit numbers (a seed and a stream
// index), a uniform from its top 53 bits and a Box-Muller normal -- no std::
// distributions, whose output differs between standard libraries. A stream is
// a function of (seed, stream) alone: the campaign's per-sample draws
// (campaign/distribution.hpp) and the simulator's noise signals (sim/sensing.hpp)
// are each one stream.
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace biped::numerics {

inline std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// The generator of stream `stream` of `seed`.
class StreamRng {
 public:
  StreamRng(std::uint64_t seed, std::uint64_t stream) { gen_.seed(mixed(seed, stream)); }
  // The 64-bit seed of stream `stream` of `seed` (what seeds this generator): a
  // seed for a further family of streams.
  static std::uint64_t mixed(std::uint64_t seed, std::uint64_t stream) {
    std::uint64_t s = seed;
    const std::uint64_t a = splitmix64(s);
    std::uint64_t t = a ^ (stream * 0xD1B54A32D192ED03ull + 0x8CB92BA72F3D8DD7ull);
    const std::uint64_t b = splitmix64(t);
    return b ^ splitmix64(t);
  }
  double uniform01() { return static_cast<double>(gen_() >> 11) * 0x1.0p-53; }  // [0, 1), 53 bits
  double uniform(double a, double b) {                                          // [a, b); a when a == b
    if (a == b) return a;
    const double x = a + (b - a) * uniform01();
    return x < b ? x : a;  // guard the rounding up to b
  }
  double normal(double mean, double std) {  // Box-Muller, the second value of each pair kept for the next call
    double z;
    if (have_spare_) {
      have_spare_ = false;
      z = spare_;
    } else {
      const double u1 = 1.0 - uniform01();  // (0, 1]
      const double u2 = uniform01();
      const double r = std::sqrt(-2.0 * std::log(u1));
      const double th = 2.0 * std::numbers::pi * u2;
      z = r * std::cos(th);
      spare_ = r * std::sin(th);
      have_spare_ = true;
    }
    return mean + std * z;
  }

 private:
  std::mt19937_64 gen_;
  bool have_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace biped::numerics
