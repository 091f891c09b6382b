// Elementary functions with a fixed, platform-independent result.
//
// std::sin, std::exp and std::log come from the platform's maths library, and different libraries
// (glibc, musl, Apple, MSVC) may differ in the last bit. The simulator promises bit-identical
// output for the same seed on every platform, so everything it computes goes through IEEE-754 basic
// operations only (+ - * /, std::sqrt, std::floor, std::frexp, std::ldexp, which the standard
// requires to be exact or correctly rounded) and through the functions below, built from those.
// The simulator's sources are compiled with -ffp-contract=off so no fused multiply-add changes a
// rounding. Accuracy: within a few ulp of the correctly rounded result (tests check 4 ulp).
#pragma once

namespace imupos::sim::detmath {

constexpr double kPi = 0x1.921fb54442d18p+1;  // pi rounded to double

// Sine and cosine. Accurate for |x| < 1e5 rad (a three-part Cody-Waite reduction); beyond that
// the result degrades gracefully. NaN for non-finite x.
double Sin(double x);
double Cos(double x);
void SinCos(double x, double* sin_x, double* cos_x);

// e^x. +inf above about 709.78, 0 below about -745.1, NaN for NaN.
double Exp(double x);

// Natural logarithm. -inf for 0, NaN for negative or NaN, +inf for +inf.
double Log(double x);

}  // namespace imupos::sim::detmath
