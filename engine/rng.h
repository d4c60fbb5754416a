// Deterministic random numbers. Every trial is seeded from (seed, stream, index) by a
// hash, never from a shared sequence, so results do not depend on the thread count
// (docs/design.md, "Determinism").
#pragma once

#include <cmath>
#include <array>
#include <cstdint>

namespace beams {

// splitmix64 finaliser: a good 64-bit mixing function.
constexpr uint64_t Mix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// the seed of one stream: e.g. (scene seed, robot, turn).
constexpr uint64_t StreamSeed(uint64_t seed, uint64_t a, uint64_t b = 0, uint64_t c = 0) {
  return Mix64(Mix64(Mix64(Mix64(seed) ^ a) ^ b) ^ c);
}

// xoshiro256** with uniform and normal draws.
class Rng {
 public:
  explicit Rng(uint64_t seed) {
    uint64_t x = seed;
    for (uint64_t& si : s_) {
      x = Mix64(x);
      si = x;
    }
  }

  uint64_t Next() {
    const uint64_t result = Rotl(s_[1] * 5, 7) * 9;
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = Rotl(s_[3], 45);
    return result;
  }

  // uniform in [0, 1).
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }

  // standard normal (Marsaglia and Tsang's ziggurat, 128 layers): one 32-bit draw and a
  // table look-up almost always, no logarithm.
  double Normal();

 private:
  static constexpr uint64_t Rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t s_[4];
};

// the ziggurat's layer tables, computed once.
struct ZigguratTables {
  std::array<uint32_t, 128> k{};
  std::array<double, 128> w{};
  std::array<double, 128> f{};
  ZigguratTables() {
    const double m1 = 2147483648.0, v = 9.91256303526217e-3;
    double dn = 3.442619855899, tn = dn;
    const double q = v / std::exp(-0.5 * dn * dn);
    k[0] = static_cast<uint32_t>((dn / q) * m1);
    k[1] = 0;
    w[0] = q / m1;
    w[127] = dn / m1;
    f[0] = 1.0;
    f[127] = std::exp(-0.5 * dn * dn);
    for (int i = 126; i >= 1; --i) {
      dn = std::sqrt(-2.0 * std::log(v / dn + std::exp(-0.5 * dn * dn)));
      k[i + 1] = static_cast<uint32_t>((dn / tn) * m1);
      tn = dn;
      f[i] = std::exp(-0.5 * dn * dn);
      w[i] = dn / m1;
    }
  }
};

inline double Rng::Normal() {
  static const ZigguratTables t;
  constexpr double kR = 3.442619855899;
  while (true) {
    const int32_t hz = static_cast<int32_t>(static_cast<uint32_t>(Next() >> 32));
    const uint32_t iz = static_cast<uint32_t>(hz) & 127u;
    const int64_t mag = hz < 0 ? -static_cast<int64_t>(hz) : hz;
    const double x = hz * t.w[iz];
    if (mag < t.k[iz]) return x;
    if (iz == 0) {
      // the tail beyond r.
      double tx, ty;
      do {
        tx = -std::log(1.0 - Uniform()) / kR;
        ty = -std::log(1.0 - Uniform());
      } while (ty + ty < tx * tx);
      return hz > 0 ? kR + tx : -kR - tx;
    }
    if (t.f[iz] + Uniform() * (t.f[iz - 1] - t.f[iz]) < std::exp(-0.5 * x * x)) return x;
  }
}

}  // namespace beams
