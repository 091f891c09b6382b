#include "imupos/sim/scenarios.hpp"

#include <cmath>
#include <functional>
#include <sstream>
#include <stdexcept>

namespace imupos::sim {
namespace {

// Rests shorter than this do not leave an estimator time to align and take a bias; the paper's
// recordings start and end with several seconds at rest.
constexpr double kMinRest_s = 3.0;

const Eigen::Vector3d kForward = Eigen::Vector3d::UnitX();
const Eigen::Vector3d kRight = -Eigen::Vector3d::UnitY();
const Eigen::Vector3d kUp = Eigen::Vector3d::UnitZ();

// Adds a hold at a turning point, unless it is zero.
void Pause(Trajectory* t, double pause_s) {
  if (pause_s > 0.0) t->Rest(pause_s);
}

Trajectory Still(Trajectory t, const ScenarioOptions& o) { return t.Rest(o.still_duration_s); }

Trajectory Forward(Trajectory t, const ScenarioOptions& o) {
  t.Rest(o.rest_before_s).Translate(kForward, o.leg_duration_s).Rest(o.rest_after_s);
  return t;
}

Trajectory ForwardBack(Trajectory t, const ScenarioOptions& o) {
  t.Rest(o.rest_before_s).Translate(kForward, o.leg_duration_s);
  Pause(&t, o.pause_s);
  t.Translate(-kForward, o.leg_duration_s).Rest(o.rest_after_s);
  return t;
}

Trajectory DiagonalReturn(Trajectory t, const ScenarioOptions& o) {
  // 1 m along the diagonal, i.e. 1/sqrt(2) m forward and 1/sqrt(2) m right.
  const Eigen::Vector3d diagonal = (kForward + kRight) * std::sqrt(0.5);
  t.Rest(o.rest_before_s).Translate(diagonal, o.leg_duration_s);
  Pause(&t, o.pause_s);
  t.Translate(-diagonal, o.leg_duration_s).Rest(o.rest_after_s);
  return t;
}

Trajectory VerticalCircle(Trajectory t, const ScenarioOptions& o) {
  t.Rest(o.rest_before_s)
      .Circle(kRight, kUp, 0.5 * o.circle_diameter_m, o.circle_duration_s)
      .Rest(o.rest_after_s);
  return t;
}

Trajectory AngularVertical(Trajectory t, const ScenarioOptions& o) {
  const double a = o.tilt_angle_rad;
  const double d = o.tilt_duration_s;
  // Out to +a, one swing through level to -a (twice the angle in twice the time: the same peak
  // rate), back to level.
  t.Rest(o.rest_before_s).Rotate(kForward, AxisFrame::kNav, a, d);
  Pause(&t, o.pause_s);
  t.Rotate(kForward, AxisFrame::kNav, -2.0 * a, 2.0 * d);
  Pause(&t, o.pause_s);
  t.Rotate(kForward, AxisFrame::kNav, a, d).Rest(o.rest_after_s);
  return t;
}

Trajectory SlowRotation(Trajectory t, const ScenarioOptions& o) {
  t.Rest(o.rest_before_s)
      .Spin(kUp, AxisFrame::kNav, o.spin_rate_rad_s, o.spin_steady_s, o.spin_ramp_s)
      .Rest(o.rest_after_s);
  return t;
}

struct ScenarioEntry {
  const char* name;
  std::function<Trajectory(Trajectory, const ScenarioOptions&)> build;
  std::function<std::string(const ScenarioOptions&)> describe;
};

std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

const std::vector<ScenarioEntry>& Entries() {
  static const std::vector<ScenarioEntry> kEntries = {
      {"still", Still,
       [](const ScenarioOptions& o) { return "rest for " + Num(o.still_duration_s) + " s"; }},
      {"forward_1m", Forward,
       [](const ScenarioOptions& o) {
         return "1 m forward (+x) in " + Num(o.leg_duration_s) + " s";
       }},
      {"forward_back_1m", ForwardBack,
       [](const ScenarioOptions& o) {
         return "1 m forward in " + Num(o.leg_duration_s) + " s, pause " + Num(o.pause_s) +
                " s, back to the start";
       }},
      {"diagonal_return_1m", DiagonalReturn,
       [](const ScenarioOptions& o) {
         return "1 m forward-right diagonal (+x,-y) in " + Num(o.leg_duration_s) + " s, pause " +
                Num(o.pause_s) + " s, back to the start";
       }},
      {"vertical_circle", VerticalCircle,
       [](const ScenarioOptions& o) {
         return "circle of diameter " + Num(o.circle_diameter_m) + " m in the right-up plane in " +
                Num(o.circle_duration_s) + " s, attitude constant";
       }},
      {"angular_vertical", AngularVertical,
       [](const ScenarioOptions& o) {
         const std::string deg = Num(o.tilt_angle_rad / kRadPerDeg);
         return "roll about forward to +" + deg + " deg in " + Num(o.tilt_duration_s) +
                " s, pause, swing to -" + deg + " deg in " + Num(2.0 * o.tilt_duration_s) +
                " s, pause, back to level; position fixed";
       }},
      {"slow_rotation", SlowRotation,
       [](const ScenarioOptions& o) {
         return "steady yaw turn at " + Num(o.spin_rate_rad_s / kRadPerDeg) + " deg/s for " +
                Num(o.spin_steady_s) + " s (ramps " + Num(o.spin_ramp_s) + " s): not a rest";
       }},
  };
  return kEntries;
}

const ScenarioEntry* Find(const std::string& name) {
  for (const auto& e : Entries()) {
    if (name == e.name) return &e;
  }
  return nullptr;
}

}  // namespace

std::string ValidateScenarioOptions(const ScenarioOptions& o) {
  std::ostringstream errors;
  auto check = [&errors](const char* key, double value, bool ok, const char* rule) {
    if (!ok || !std::isfinite(value)) {
      if (errors.tellp() > 0) errors << "; ";
      errors << key << " = " << value << ": " << rule;
    }
  };
  check("gravity_m_s2", o.gravity_m_s2, o.gravity_m_s2 > 0.0, "must be > 0 (m/s^2)");
  check("roll_rad", o.roll_rad, std::fabs(o.roll_rad) < 1.5, "must be within +-1.5 (rad)");
  check("pitch_rad", o.pitch_rad, std::fabs(o.pitch_rad) < 1.5, "must be within +-1.5 (rad)");
  check("rest_before_s", o.rest_before_s, o.rest_before_s >= kMinRest_s, "must be >= 3 (s)");
  check("rest_after_s", o.rest_after_s, o.rest_after_s >= kMinRest_s, "must be >= 3 (s)");
  check("leg_duration_s", o.leg_duration_s, o.leg_duration_s > 0.0, "must be > 0 (s)");
  check("pause_s", o.pause_s, o.pause_s >= 0.0, "must be >= 0 (s)");
  check("circle_diameter_m", o.circle_diameter_m, o.circle_diameter_m > 0.0, "must be > 0 (m)");
  check("circle_duration_s", o.circle_duration_s, o.circle_duration_s > 0.0, "must be > 0 (s)");
  check("tilt_angle_rad", o.tilt_angle_rad, std::fabs(o.tilt_angle_rad) <= 3.15,
        "must be within +-pi (rad)");
  check("tilt_duration_s", o.tilt_duration_s, o.tilt_duration_s > 0.0, "must be > 0 (s)");
  check("spin_rate_rad_s", o.spin_rate_rad_s, true, "must be finite (rad/s)");
  check("spin_steady_s", o.spin_steady_s, o.spin_steady_s > 0.0, "must be > 0 (s)");
  check("spin_ramp_s", o.spin_ramp_s, o.spin_ramp_s >= 0.0, "must be >= 0 (s)");
  check("still_duration_s", o.still_duration_s, o.still_duration_s > 0.0, "must be > 0 (s)");
  return errors.str();
}

std::vector<std::string> ScenarioNames() {
  std::vector<std::string> names;
  for (const auto& e : Entries()) names.emplace_back(e.name);
  return names;
}

bool IsScenario(const std::string& name) { return Find(name) != nullptr; }

std::string ScenarioDescription(const std::string& name, const ScenarioOptions& options) {
  const ScenarioEntry* e = Find(name);
  return e ? e->describe(options) : std::string();
}

Trajectory MakeScenario(const std::string& name, const ScenarioOptions& options) {
  const ScenarioEntry* e = Find(name);
  if (!e) {
    std::string known;
    for (const auto& n : ScenarioNames()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown scenario '" + name + "' (known: " + known + ")");
  }
  const std::string problems = ValidateScenarioOptions(options);
  if (!problems.empty()) throw std::invalid_argument("scenario options: " + problems);
  Trajectory start(AttitudeFromRollPitch(options.roll_rad, options.pitch_rad),
                   options.gravity_m_s2);
  return e->build(std::move(start), options);
}

}  // namespace imupos::sim
