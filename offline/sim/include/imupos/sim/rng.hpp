// A seeded random number generator whose output is fixed by its definition, not by the standard
// library: std::mt19937 is portable but std::normal_distribution is not (each library has its own
// algorithm). Integers: xoshiro256** (Blackman and Vigna, 2018), state filled by splitmix64 from
// (seed, stream). Normals: Marsaglia's polar method on top of detmath::Log and std::sqrt.
#pragma once

#include <array>
#include <cstdint>

namespace imupos::sim {

// One step of splitmix64: advances *state and returns the next output.
std::uint64_t SplitMix64(std::uint64_t* state);

class Rng {
 public:
  // Different streams of one seed are independent sequences: the simulator gives each error
  // source its own stream, so e.g. the gyro noise does not change when the accelerometer model
  // does.
  explicit Rng(std::uint64_t seed, std::uint64_t stream = 0);
  // A generator with the given raw xoshiro256** state (not all zero), e.g. for reference vectors.
  static Rng FromState(const std::array<std::uint64_t, 4>& state);

  std::uint64_t NextU64();
  // Uniform on [0, 1) with 53 random bits.
  double Uniform01();
  // Uniform on [-half_width, half_width).
  double UniformSymmetric(double half_width);
  // Standard normal N(0, 1).
  double Gaussian();

 private:
  std::uint64_t s_[4];
  bool have_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace imupos::sim
