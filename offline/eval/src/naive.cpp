#include "imupos/eval/naive.hpp"

#include <cmath>

#include "imupos/core/conventions.hpp"
#include "imupos/eval/metrics.hpp"

namespace imupos::eval {
namespace {

// Attitude with nav z along the measured specific force and nav x the horizontal projection of
// body x (zero heading), from a mean specific force in body axes.
Eigen::Quaterniond LevelAttitude(const Eigen::Vector3d& f_body) {
  const Eigen::Vector3d z_b = f_body.normalized();
  Eigen::Vector3d x_b = Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitX().dot(z_b) * z_b;
  if (x_b.norm() < 1e-6) {  // body x vertical: use body y to define the heading instead
    x_b = Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitY().dot(z_b) * z_b;
  }
  x_b.normalize();
  const Eigen::Vector3d y_b = z_b.cross(x_b);
  Eigen::Matrix3d r_nav_body;
  r_nav_body.row(0) = x_b.transpose();
  r_nav_body.row(1) = y_b.transpose();
  r_nav_body.row(2) = z_b.transpose();
  return Eigen::Quaterniond(r_nav_body).normalized();
}

Eigen::Quaterniond RotationVector(const Eigen::Vector3d& theta) {
  const double a = theta.norm();
  if (a < 1e-12) return Eigen::Quaterniond(1.0, 0.5 * theta.x(), 0.5 * theta.y(), 0.5 * theta.z());
  return Eigen::Quaterniond(Eigen::AngleAxisd(a, theta / a));
}

}  // namespace

std::vector<csv::TrajRow> NaiveStrapdown(const std::vector<core::ImuSample>& samples,
                                         const NaiveOptions& options) {
  // Usable samples only: finite and strictly increasing in time.
  std::vector<core::ImuSample> s;
  s.reserve(samples.size());
  for (const auto& x : samples) {
    if (!x.accel_m_s2.allFinite() || !x.gyro_rad_s.allFinite()) continue;
    if (!s.empty() && x.t_ns <= s.back().t_ns) continue;
    s.push_back(x);
  }
  std::vector<csv::TrajRow> out;
  if (s.empty()) return out;
  // Prefix sums for window means.
  std::vector<Eigen::Vector3d> sum_f(s.size() + 1, Eigen::Vector3d::Zero());
  std::vector<Eigen::Vector3d> sum_w(s.size() + 1, Eigen::Vector3d::Zero());
  for (std::size_t i = 0; i < s.size(); ++i) {
    sum_f[i + 1] = sum_f[i] + s[i].accel_m_s2;
    sum_w[i + 1] = sum_w[i] + s[i].gyro_rad_s;
  }
  const auto window_ns = static_cast<std::int64_t>(std::llround(options.align_s * core::kNsPerS));
  // Mean over samples [a, b).
  auto mean = [&](const std::vector<Eigen::Vector3d>& sum, std::size_t a, std::size_t b) {
    return Eigen::Vector3d((sum[b] - sum[a]) / static_cast<double>(b - a));
  };

  // First alignment: samples in [t0, t0 + align_s], at least one.
  std::size_t end = 0;
  while (end < s.size() && s[end].t_ns - s[0].t_ns <= window_ns) ++end;
  Eigen::Vector3d f0 = mean(sum_f, 0, end);
  Eigen::Quaterniond q = LevelAttitude(f0);
  double g = f0.norm();
  Eigen::Vector3d gyro_bias = mean(sum_w, 0, end);
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();

  std::size_t next_restart = 0;
  std::size_t window_begin = 0;  // first sample within align_s before the current one
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    while (window_begin < i && s[i].t_ns - s[window_begin].t_ns > window_ns) ++window_begin;
    bool restart = false;
    while (next_restart < options.restart_times_s.size() &&
           core::NsToS(s[i].t_ns) >= options.restart_times_s[next_restart]) {
      restart = true;
      ++next_restart;
    }
    if (restart && i > 0) {
      v.setZero();
      if (options.realign_at_restarts && i > window_begin) {
        const Eigen::Vector3d f = mean(sum_f, window_begin, i);
        const double yaw = TwistAboutZ(q);
        q = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * LevelAttitude(f);
        g = f.norm();
        gyro_bias = mean(sum_w, window_begin, i);
      }
    }
    if (i > 0) {
      const double dt = core::NsToS(s[i].t_ns - s[i - 1].t_ns);
      q = (q * RotationVector((s[i].gyro_rad_s - gyro_bias) * dt)).normalized();
      const Eigen::Vector3d a = q * s[i].accel_m_s2 - Eigen::Vector3d(0.0, 0.0, g);
      p += v * dt + 0.5 * a * dt * dt;
      v += a * dt;
    }
    csv::TrajRow row;
    row.t_s = core::NsToS(s[i].t_ns);
    row.p_nav_m = p;
    row.v_nav_m_s = v;
    row.q_nav_body = q;
    row.still = false;
    out.push_back(row);
  }
  return out;
}

}  // namespace imupos::eval
