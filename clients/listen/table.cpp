#include "listen/table.hpp"

#include <cstdio>
#include <mutex>
#include <vector>

#include "imupos/cli/terminal.hpp"
#include "imupos/core/conventions.hpp"
#include "imupos/dds/convert.hpp"

namespace imupos::listen {
namespace {

// The table is redrawn this often on a terminal.
constexpr double kRedraw_s = 0.2;

}  // namespace

Table::Table(double period_s)
    : tty_(cli::IsTerminal(stdout)), period_s_(tty_ ? kRedraw_s : period_s) {}

void Table::Maybe(Store* store, double elapsed_s, bool final) {
  if (!final && elapsed_s - last_s_ < period_s_) return;
  const double dt = elapsed_s - last_s_;
  last_s_ = elapsed_s;
  std::vector<std::string> lines;
  {
    std::lock_guard<std::mutex> lock(store->mutex);
    if (tty_) lines.push_back(Header());
    for (auto& [id, d] : store->devices) {
      const std::uint64_t before = last_count_[id];
      last_count_[id] = d.poses;
      const double rate = dt > 0.0 ? static_cast<double>(d.poses - before) / dt : 0.0;
      lines.push_back(Line(id, d, rate));
    }
  }
  if (lines.empty() || (lines.size() == 1 && tty_)) {
    lines.assign(1, "imupos-listen: waiting for imupos-service (no device yet)");
  }
  if (tty_) {
    if (drawn_ > 0) std::printf("\x1b[%dA", drawn_);  // back to the table's first line
    for (const auto& l : lines) std::printf("\x1b[2K%s\n", l.c_str());
    drawn_ = static_cast<int>(lines.size());
  } else {
    for (const auto& l : lines) std::printf("[%7.1f s] %s\n", elapsed_s, l.c_str());
  }
  std::fflush(stdout);
}

std::string Table::Header() {
  char text[256];
  std::snprintf(text, sizeof text, "%-15s %9s %8s %8s %8s  %-9s %-5s %9s  %-14s %8s %7s", "device",
                "t (s)", "x (m)", "y (m)", "z (m)", "state", "still", "drift age", "bias", "poses",
                "rate/s");
  return text;
}

std::string Table::Line(const std::string& id, const Device& d, double rate) {
  char pose[128] = "    (no pose yet)";
  if (d.have_pose) {
    const auto& p = d.pose.p_nav_m();
    std::snprintf(pose, sizeof pose, "%9.3f %+8.3f %+8.3f %+8.3f", core::NsToS(d.pose.t_ns()),
                  p.x(), p.y(), p.z());
  }
  const char* state = d.have_stillness ? core::ToString(dds::ToCore(d.stillness.state())) : "-";
  const char* still = d.have_pose ? (d.pose.still() ? "yes" : "no") : "-";
  char drift[32] = "-";
  if (d.have_pose) std::snprintf(drift, sizeof drift, "%7.2f s", d.pose.time_since_zupt_s());
  char bias[32] = "none yet";
  if (d.have_bias && d.bias.valid()) {
    std::snprintf(bias, sizeof bias, "#%llu %s",
                  static_cast<unsigned long long>(d.bias.estimate_seq()),
                  d.bias.accepted() ? "accepted" : "rejected");
  }
  char text[320];
  std::snprintf(text, sizeof text, "%-15s %-35s  %-9s %-5s %9s  %-14s %8llu %7.0f", id.c_str(),
                pose, state, still, drift, bias, static_cast<unsigned long long>(d.poses), rate);
  return text;
}

}  // namespace imupos::listen
