#include "headset/progress.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "imupos/cli/terminal.hpp"

namespace imupos::headset {
namespace {

// How often the progress bar is redrawn on a terminal, and a plain line printed otherwise.
constexpr double kBarPeriod_s = 0.1;
constexpr double kLinePeriod_s = 2.0;

}  // namespace

Progress::Progress(std::size_t total, double span_s)
    : total_(total), span_s_(span_s), tty_(cli::IsTerminal(stderr)) {}

void Progress::Update(std::size_t done, double sent_s, std::uint64_t samples, double elapsed_s,
                      bool final) {
  const double period = tty_ ? kBarPeriod_s : kLinePeriod_s;
  if (!final && elapsed_s - last_s_ < period) return;
  last_s_ = elapsed_s;
  const double fraction = total_ > 0 ? static_cast<double>(done) / static_cast<double>(total_) : 1;
  const double rate = elapsed_s > 0.0 ? static_cast<double>(samples) / elapsed_s : 0.0;
  if (tty_) {
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(std::lround(fraction * kWidth));
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(kWidth, '-');
    std::fprintf(stderr, "\r  [%s] %3.0f %%  %6.1f / %.1f s  %8llu samples  %7.0f /s ", bar.c_str(),
                 100.0 * fraction, sent_s, span_s_, static_cast<unsigned long long>(samples), rate);
    if (final) std::fputc('\n', stderr);
  } else {
    std::fprintf(stderr, "imupos-headset: %3.0f %%  %.1f / %.1f s of data, %llu samples, %.0f /s\n",
                 100.0 * fraction, sent_s, span_s_, static_cast<unsigned long long>(samples), rate);
  }
  std::fflush(stderr);
}

}  // namespace imupos::headset
