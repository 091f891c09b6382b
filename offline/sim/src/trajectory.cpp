#include "imupos/sim/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "geometry.hpp"
#include "imupos/sim/det_math.hpp"

namespace imupos::sim {
namespace {

// Progress and its first two derivatives with respect to normalised time tau.
struct ProfileValue {
  double s = 0.0;
  double ds = 0.0;
  double dds = 0.0;
};

ProfileValue EvalProfile(Profile profile, double tau) {
  const double t2 = tau * tau;
  const double t3 = t2 * tau;
  const double one_minus = 1.0 - tau;
  switch (profile) {
    case Profile::kMinimumJerk:
      return {t3 * (10.0 + tau * (-15.0 + 6.0 * tau)), 30.0 * t2 * (one_minus * one_minus),
              60.0 * tau * one_minus * (1.0 - 2.0 * tau)};
    case Profile::kConstantRate:
      return {tau, 1.0, 0.0};
    case Profile::kRampUp:
      return {t2 * t2 * (5.0 + tau * (-6.0 + 2.0 * tau)),
              2.0 * t3 * (10.0 + tau * (-15.0 + 6.0 * tau)), 60.0 * t2 * (one_minus * one_minus)};
    case Profile::kRampDown: {
      const ProfileValue up = EvalProfile(Profile::kRampUp, one_minus);
      return {1.0 - up.s, up.ds, -up.dds};
    }
  }
  return {};
}

std::string Describe(std::size_t index, const Segment& segment) {
  std::ostringstream os;
  os << "segment " << index;
  if (!segment.label.empty()) os << " (" << segment.label << ")";
  return os.str();
}

bool FiniteVector(const Eigen::Vector3d& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

// Unit vector along v; throws when v is zero or not finite.
Eigen::Vector3d Normalised(const Eigen::Vector3d& v, const std::string& what) {
  const double n = geom::Norm(v);
  if (!FiniteVector(v) || !(n > 1e-12)) {
    std::ostringstream os;
    os << what << " = (" << v.x() << ", " << v.y() << ", " << v.z()
       << "): must be a finite, non-zero direction";
    throw std::invalid_argument(os.str());
  }
  return v / n;
}

}  // namespace

Trajectory::Trajectory(const Eigen::Quaterniond& q_nav_body_start, double gravity_m_s2)
    : q_start_(q_nav_body_start), gravity_m_s2_(gravity_m_s2) {
  if (!(gravity_m_s2 > 0.0) || !std::isfinite(gravity_m_s2)) {
    std::ostringstream os;
    os << "gravity_m_s2 = " << gravity_m_s2 << ": must be positive and finite (m/s^2)";
    throw std::invalid_argument(os.str());
  }
  const double n = std::sqrt(q_start_.w() * q_start_.w() + q_start_.x() * q_start_.x() +
                             q_start_.y() * q_start_.y() + q_start_.z() * q_start_.z());
  if (!std::isfinite(n) || std::fabs(n - 1.0) > 1e-9) {
    throw std::invalid_argument("q_nav_body_start: must be a unit quaternion");
  }
}

Trajectory& Trajectory::Add(const Segment& segment) {
  const std::size_t index = segments_.size();
  const std::string where = Describe(index, segment);
  if (!(segment.duration_s > 0.0) || !std::isfinite(segment.duration_s)) {
    std::ostringstream os;
    os << where << ": duration_s = " << segment.duration_s << ": must be positive and finite (s)";
    throw std::invalid_argument(os.str());
  }
  Start start;
  start.t0_s = duration_s_;
  if (index == 0) {
    start.q0_nav_body = q_start_;
  } else {
    const TruthState end = Evaluate(index - 1, segments_[index - 1].duration_s);
    start.p0_nav_m = end.p_nav_m;
    start.q0_nav_body = end.q_nav_body;
  }
  Segment stored = segment;
  if (segment.path == PathKind::kLine && !FiniteVector(segment.displacement_nav_m)) {
    throw std::invalid_argument(where + ": displacement_nav_m: must be finite (m)");
  }
  if (segment.path == PathKind::kCircle) {
    if (!(segment.circle_radius_m >= 0.0) || !std::isfinite(segment.circle_radius_m)) {
      std::ostringstream os;
      os << where << ": circle_radius_m = " << segment.circle_radius_m
         << ": must be non-negative and finite (m)";
      throw std::invalid_argument(os.str());
    }
    if (!std::isfinite(segment.circle_turns)) {
      throw std::invalid_argument(where + ": circle_turns: must be finite");
    }
    start.circle_u = Normalised(segment.circle_start_dir_nav, where + ": circle_start_dir_nav");
    const Eigen::Vector3d w_raw =
        segment.circle_centre_dir_nav -
        start.circle_u * geom::Dot(segment.circle_centre_dir_nav, start.circle_u);
    start.circle_w = Normalised(
        w_raw, where + ": circle_centre_dir_nav (the part orthogonal to circle_start_dir_nav)");
  }
  if (segment.rotates) {
    if (!std::isfinite(segment.rotation_angle_rad)) {
      throw std::invalid_argument(where + ": rotation_angle_rad: must be finite (rad)");
    }
    const Eigen::Vector3d axis = Normalised(segment.rotation_axis, where + ": rotation_axis");
    stored.rotation_axis = axis;
    // A rotation about a nav axis a is the rotation about the body axis R0^T a: q(a) q0 =
    // q0 q(R0^T a). Storing the body axis makes both cases one formula.
    start.axis_body = segment.rotation_axis_frame == AxisFrame::kBody
                          ? axis
                          : geom::MulMatTVec(geom::ToMatrix(start.q0_nav_body), axis);
  }
  segments_.push_back(stored);
  starts_.push_back(start);
  duration_s_ = start.t0_s + segment.duration_s;
  return *this;
}

Trajectory& Trajectory::Rest(double duration_s) {
  Segment s;
  s.label = "rest";
  s.duration_s = duration_s;
  return Add(s);
}

Trajectory& Trajectory::Translate(const Eigen::Vector3d& displacement_nav_m, double duration_s) {
  Segment s;
  s.label = "translate";
  s.duration_s = duration_s;
  s.path = PathKind::kLine;
  s.displacement_nav_m = displacement_nav_m;
  return Add(s);
}

Trajectory& Trajectory::Rotate(const Eigen::Vector3d& axis, AxisFrame frame, double angle_rad,
                               double duration_s) {
  Segment s;
  s.label = "rotate";
  s.duration_s = duration_s;
  s.rotates = true;
  s.rotation_axis = axis;
  s.rotation_axis_frame = frame;
  s.rotation_angle_rad = angle_rad;
  return Add(s);
}

Trajectory& Trajectory::Circle(const Eigen::Vector3d& start_dir_nav,
                               const Eigen::Vector3d& centre_dir_nav, double radius_m,
                               double duration_s) {
  Segment s;
  s.label = "circle";
  s.duration_s = duration_s;
  s.path = PathKind::kCircle;
  s.circle_start_dir_nav = start_dir_nav;
  s.circle_centre_dir_nav = centre_dir_nav;
  s.circle_radius_m = radius_m;
  return Add(s);
}

Trajectory& Trajectory::Spin(const Eigen::Vector3d& axis, AxisFrame frame, double rate_rad_s,
                             double steady_s, double ramp_s) {
  if (!(ramp_s >= 0.0) || !std::isfinite(ramp_s)) {
    std::ostringstream os;
    os << "spin: ramp_s = " << ramp_s << ": must be non-negative and finite (s)";
    throw std::invalid_argument(os.str());
  }
  Segment s;
  s.rotates = true;
  s.rotation_axis = axis;
  s.rotation_axis_frame = frame;
  // The axis of the later segments is given in the same frame; for a body axis that is still
  // the same body axis, and for a nav axis the same nav axis, so the turn stays about one axis.
  if (ramp_s > 0.0) {
    s.label = "spin ramp up";
    s.duration_s = ramp_s;
    s.rotation_profile = Profile::kRampUp;
    s.rotation_angle_rad = 0.5 * rate_rad_s * ramp_s;
    Add(s);
  }
  if (steady_s != 0.0 || ramp_s == 0.0) {  // a zero steady part is allowed between ramps
    s.label = "spin steady";
    s.duration_s = steady_s;
    s.rotation_profile = Profile::kConstantRate;
    s.rotation_angle_rad = rate_rad_s * steady_s;
    Add(s);
  }
  if (ramp_s > 0.0) {
    s.label = "spin ramp down";
    s.duration_s = ramp_s;
    s.rotation_profile = Profile::kRampDown;
    s.rotation_angle_rad = 0.5 * rate_rad_s * ramp_s;
    Add(s);
  }
  return *this;
}

std::size_t Trajectory::SegmentIndex(double t_s) const {
  const auto it = std::upper_bound(starts_.begin(), starts_.end(), t_s,
                                   [](double t, const Start& s) { return t < s.t0_s; });
  if (it == starts_.begin()) return 0;
  return static_cast<std::size_t>(it - starts_.begin()) - 1;
}

TruthState Trajectory::Evaluate(std::size_t i, double local_s) const {
  const Segment& seg = segments_[i];
  const Start& start = starts_[i];
  const double T = seg.duration_s;
  const double tau = std::min(1.0, std::max(0.0, local_s / T));

  TruthState out;
  out.segment = i;
  out.still = seg.IsRest();
  out.p_nav_m = start.p0_nav_m;
  out.q_nav_body = start.q0_nav_body;

  if (seg.path == PathKind::kLine) {
    const ProfileValue pr = EvalProfile(seg.path_profile, tau);
    const Eigen::Vector3d& d = seg.displacement_nav_m;
    out.p_nav_m = start.p0_nav_m + d * pr.s;
    out.v_nav_m_s = d * (pr.ds / T);
    out.a_nav_m_s2 = d * (pr.dds / (T * T));
  } else if (seg.path == PathKind::kCircle) {
    const ProfileValue pr = EvalProfile(seg.path_profile, tau);
    const double sweep = 2.0 * detmath::kPi * seg.circle_turns;
    const double phi = sweep * pr.s;
    const double dphi = sweep * pr.ds / T;
    const double ddphi = sweep * pr.dds / (T * T);
    double s = 0.0;
    double c = 0.0;
    detmath::SinCos(phi, &s, &c);
    const double r = seg.circle_radius_m;
    const Eigen::Vector3d& u = start.circle_u;
    const Eigen::Vector3d& w = start.circle_w;
    const Eigen::Vector3d tangent = u * c + w * s;
    const Eigen::Vector3d inward = w * c - u * s;
    out.p_nav_m = start.p0_nav_m + (u * s + w * (1.0 - c)) * r;
    out.v_nav_m_s = tangent * (r * dphi);
    out.a_nav_m_s2 = tangent * (r * ddphi) + inward * (r * dphi * dphi);
  }

  if (seg.rotates) {
    const ProfileValue pr = EvalProfile(seg.rotation_profile, tau);
    const double angle = seg.rotation_angle_rad;
    out.q_nav_body =
        geom::Mul(start.q0_nav_body, geom::FromAxisAngle(start.axis_body, angle * pr.s));
    out.w_body_rad_s = start.axis_body * (angle * pr.ds / T);
    out.dw_body_rad_s2 = start.axis_body * (angle * pr.dds / (T * T));
  }

  const Eigen::Vector3d a_plus_g = out.a_nav_m_s2 + Eigen::Vector3d(0.0, 0.0, gravity_m_s2_);
  out.f_body_m_s2 = geom::MulMatTVec(geom::ToMatrix(out.q_nav_body), a_plus_g);
  out.t_s = start.t0_s + local_s;
  return out;
}

TruthState Trajectory::At(double t_s) const {
  if (segments_.empty()) {
    TruthState rest;
    rest.t_s = t_s;
    rest.q_nav_body = q_start_;
    rest.f_body_m_s2 =
        geom::MulMatTVec(geom::ToMatrix(q_start_), Eigen::Vector3d(0.0, 0.0, gravity_m_s2_));
    rest.still = true;
    return rest;
  }
  const double t = std::min(duration_s_, std::max(0.0, t_s));
  const std::size_t i = SegmentIndex(t);
  TruthState out = Evaluate(i, t - starts_[i].t0_s);
  out.t_s = t_s;
  return out;
}

bool Trajectory::RestAt(double t_s) const {
  if (segments_.empty()) return true;
  const double t = std::min(duration_s_, std::max(0.0, t_s));
  return segments_[SegmentIndex(t)].IsRest();
}

Eigen::Quaterniond AttitudeFromRollPitch(double roll_rad, double pitch_rad) {
  const Eigen::Quaterniond qy = geom::FromAxisAngle(Eigen::Vector3d::UnitY(), pitch_rad);
  const Eigen::Quaterniond qx = geom::FromAxisAngle(Eigen::Vector3d::UnitX(), roll_rad);
  return geom::Mul(qy, qx);
}

}  // namespace imupos::sim
