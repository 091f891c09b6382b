#include "imupos/sim/det_math.hpp"

#include <cmath>
#include <cstdint>
#include <limits>

namespace imupos::sim::detmath {
namespace {

// 2/pi, and pi/2 split in three parts: the first two have 33 significant bits, so k * part is
// exact for |k| < 2^20 and the reduction x - k * pi/2 keeps about 120 bits of pi/2.
constexpr double kTwoOverPi = 0x1.45f306dc9c883p-1;
constexpr double kPiOver2Hi = 0x1.921fb544p+0;
constexpr double kPiOver2Mid = 0x1.0b4611a6p-34;
constexpr double kPiOver2Lo = 0x1.3198a2e037073p-69;

// ln 2 split: the high part has 33 bits (k * hi exact for the |k| <= 1100 that Exp and Log meet).
constexpr double kLn2Hi = 0x1.62e42ffp-1;
constexpr double kLn2Lo = -0x1.718432a1b0e26p-35;
constexpr double kInvLn2 = 0x1.71547652b82fep+0;
constexpr double kSqrtHalf = 0x1.6a09e667f3bcdp-1;

constexpr double InvFactorial(int n) {
  double f = 1.0;
  for (int i = 2; i <= n; ++i) f *= i;  // exact: 20! < 2^63 and every partial product fits
  return 1.0 / f;
}

// Taylor series on |r| <= pi/4, by Horner in r^2: sin r = r sum_n (-1)^n r^2n / (2n+1)! to
// n = 8 and cos r = sum_n (-1)^n r^2n / (2n)! to n = 9; the first omitted terms are below 1e-19.
double SinKernel(double r) {
  const double r2 = r * r;
  double p = InvFactorial(17);
  for (int n = 7; n >= 1; --n)
    p = ((n % 2) ? -InvFactorial(2 * n + 1) : InvFactorial(2 * n + 1)) + r2 * p;
  return r + r * (r2 * p);
}

double CosKernel(double r) {
  const double r2 = r * r;
  double p = -InvFactorial(18);
  for (int n = 8; n >= 1; --n) p = ((n % 2) ? -InvFactorial(2 * n) : InvFactorial(2 * n)) + r2 * p;
  return 1.0 + r2 * p;
}

// x = k * pi/2 + r with |r| <= about pi/4; returns k mod 4.
int Reduce(double x, double* r) {
  const double k = std::floor(x * kTwoOverPi + 0.5);
  *r = ((x - k * kPiOver2Hi) - k * kPiOver2Mid) - k * kPiOver2Lo;
  const double k_mod4 = k - 4.0 * std::floor(k * 0.25);  // exact for |k| < 2^52
  return static_cast<int>(k_mod4);
}

}  // namespace

void SinCos(double x, double* sin_x, double* cos_x) {
  if (!std::isfinite(x)) {
    *sin_x = *cos_x = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  double r = 0.0;
  const int quadrant = Reduce(x, &r);
  const double s = SinKernel(r);
  const double c = CosKernel(r);
  switch (quadrant) {
    case 0:
      *sin_x = s;
      *cos_x = c;
      break;
    case 1:
      *sin_x = c;
      *cos_x = -s;
      break;
    case 2:
      *sin_x = -s;
      *cos_x = -c;
      break;
    default:
      *sin_x = -c;
      *cos_x = s;
      break;
  }
}

double Sin(double x) {
  double s = 0.0;
  double c = 0.0;
  SinCos(x, &s, &c);
  return s;
}

double Cos(double x) {
  double s = 0.0;
  double c = 0.0;
  SinCos(x, &s, &c);
  return c;
}

double Exp(double x) {
  if (std::isnan(x)) return x;
  if (x > 709.782712893384) return std::numeric_limits<double>::infinity();
  if (x < -745.2) return 0.0;
  const double k = std::floor(x * kInvLn2 + 0.5);
  const double r = (x - k * kLn2Hi) - k * kLn2Lo;  // |r| <= about 0.347
  // Taylor series to r^16: the first omitted term is below 1e-22.
  double p = InvFactorial(16);
  for (int n = 15; n >= 1; --n) p = InvFactorial(n) + r * p;
  const double e_r = 1.0 + r * p;
  return std::ldexp(e_r, static_cast<int>(k));
}

double Log(double x) {
  if (std::isnan(x) || x < 0.0) return std::numeric_limits<double>::quiet_NaN();
  if (x == 0.0) return -std::numeric_limits<double>::infinity();
  if (std::isinf(x)) return x;
  int e = 0;
  double m = std::frexp(x, &e);  // x = m * 2^e, m in [0.5, 1)
  if (m < kSqrtHalf) {
    m *= 2.0;
    --e;
  }
  // ln m = 2 atanh(f), f = (m - 1) / (m + 1), |f| <= 0.1716: the series to f^23 leaves < 1e-19.
  const double f = (m - 1.0) / (m + 1.0);
  const double s = f * f;
  double p = 1.0 / 23.0;
  for (int n = 21; n >= 1; n -= 2) p = 1.0 / n + s * p;
  const double ln_m = 2.0 * f * p;
  const double k = static_cast<double>(e);
  return k * kLn2Hi + (ln_m + k * kLn2Lo);
}

}  // namespace imupos::sim::detmath
