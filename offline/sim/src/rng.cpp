#include "imupos/sim/rng.hpp"

#include <cmath>

#include "imupos/sim/det_math.hpp"

namespace imupos::sim {
namespace {

constexpr std::uint64_t Rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

}  // namespace

std::uint64_t SplitMix64(std::uint64_t* state) {
  std::uint64_t z = (*state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

Rng::Rng(std::uint64_t seed, std::uint64_t stream) {
  // Mix the stream number first so that (seed, stream) and (seed + 1, stream - 1) share nothing.
  std::uint64_t stream_state = stream;
  std::uint64_t state = seed ^ SplitMix64(&stream_state);
  for (auto& word : s_) word = SplitMix64(&state);
  // splitmix64 is a bijection of its counter, so four consecutive outputs are never all zero.
}

Rng Rng::FromState(const std::array<std::uint64_t, 4>& state) {
  Rng rng(0);
  for (int i = 0; i < 4; ++i) rng.s_[i] = state[i];
  return rng;
}

std::uint64_t Rng::NextU64() {
  const std::uint64_t result = Rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = Rotl(s_[3], 45);
  return result;
}

double Rng::Uniform01() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }

double Rng::UniformSymmetric(double half_width) { return half_width * (2.0 * Uniform01() - 1.0); }

double Rng::Gaussian() {
  if (have_spare_) {
    have_spare_ = false;
    return spare_;
  }
  // Marsaglia polar method: a point uniform in the unit disc gives two independent normals.
  double u = 0.0;
  double v = 0.0;
  double s = 0.0;
  do {
    u = 2.0 * Uniform01() - 1.0;
    v = 2.0 * Uniform01() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double factor = std::sqrt(-2.0 * detmath::Log(s) / s);
  spare_ = v * factor;
  have_spare_ = true;
  return u * factor;
}

}  // namespace imupos::sim
