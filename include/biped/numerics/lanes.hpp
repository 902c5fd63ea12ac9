#pragma once
// Lanes: one value per robot of a batch (sim/batch.hpp). The kernels that a
// batch runs on several robots at once (the model's H, B, G, the SPD solve,
// the sines and cosines, the WNN's exponentials) are templates over the type D
// of one value: `double` (one robot, the ordinary path) or `Lane4`, four
// robots in one GCC/Clang vector (one AVX2 register in an x86-64-v3 build).
// Every operation is the same IEEE operation lane by lane, so a lane computes
// the bits the double instantiation computes, provided the file is compiled
// without contraction (-ffp-contract=off; see numerics/fast_math.hpp).
//
// A comparison gives a Mask<D>: bool for double, a vector of all-ones /
// all-zeros integers for Lane4; `select(m, a, b)` is m ? a : b either way.
#include <cmath>

#include "biped/numerics/fast_math_kernels.hpp"

namespace biped::lanes {

using Lane4 = fast_math::Block4;
using Lane8 = fast_math::Block8;  // the x86-64-v4 (AVX-512) build's
inline constexpr int kLanes = 4;

template <typename D>
using Mask = decltype(D{} < D{});

template <typename M, typename D>
BIPED_KERNEL D select(M m, D a, D b) {
  return m ? a : b;
}

// v in every lane (D{} + v: GCC widens the scalar).
template <typename D>
BIPED_KERNEL D splat(double v) {
  return D{} + v;
}

// |x|: the sign bit cleared, as std::abs does.
BIPED_KERNEL double abs(double x) { return std::abs(x); }
BIPED_KERNEL Lane4 abs(Lane4 x) {
  return std::bit_cast<Lane4>(std::bit_cast<fast_math::Block4Bits>(x) & ~(fast_math::Block4Bits{} + (1ull << 63)));
}
BIPED_KERNEL Lane8 abs(Lane8 x) {
  return std::bit_cast<Lane8>(std::bit_cast<fast_math::Block8Bits>(x) & ~(fast_math::Block8Bits{} + (1ull << 63)));
}

// std::max(a, b) / std::min(a, b) lane by lane: b when a < b (resp. b < a), else a (a NaN b keeps a).
template <typename D>
BIPED_KERNEL D max(D a, D b) {
  return a < b ? b : a;
}
template <typename D>
BIPED_KERNEL D min(D a, D b) {
  return b < a ? b : a;
}

// sqrt lane by lane (correctly rounded, so every lane is std::sqrt's bits).
BIPED_KERNEL double sqrt(double x) { return std::sqrt(x); }
template <typename L>
BIPED_KERNEL L sqrt_lanes(L x) {
  L r;
  for (int l = 0; l < static_cast<int>(sizeof(L) / sizeof(double)); ++l) r[l] = __builtin_sqrt(x[l]);
  return r;
}
BIPED_KERNEL Lane4 sqrt(Lane4 x) { return sqrt_lanes(x); }
BIPED_KERNEL Lane8 sqrt(Lane8 x) { return sqrt_lanes(x); }

BIPED_KERNEL bool any(bool m) { return m; }
BIPED_KERNEL bool any(Mask<Lane4> m) { return (m[0] | m[1] | m[2] | m[3]) != 0; }
BIPED_KERNEL bool any(Mask<Lane8> m) { return (m[0] | m[1] | m[2] | m[3] | m[4] | m[5] | m[6] | m[7]) != 0; }

// The lanes of a vector type (1 for double).
template <typename D>
inline constexpr int width = sizeof(D) / sizeof(double);

}  // namespace biped::lanes
