// SPDX-License-Identifier: MIT
//! @file
//! arms_replay: runs a recorded joint command stream through
//! arms::JointTrajectoryModifier (step 1, the velocity/acceleration QP, and
//! step 2, the angle-limit lookahead: paper eq. (1)-(3)) and writes the
//! references with the per-sample diagnostics, one CSV row per sample.
//! With `--controller psmc` the references also drive PSMC (eq. (4)) through
//! arms::JointController at Tc = T / decimation, either open loop on a
//! recorded `theta` column or closed loop on the mock plant (`--plant mock`).
//!
//!   arms_replay --joint theta32 --input commands.csv --output references.csv --summary
//!   arms_replay --input log.csv --controller psmc            # open loop on log.csv's theta
//!   arms_replay --input commands.csv --controller psmc --plant mock --plant-inertia 0.03
//!
//! Input: a header row, a column `cmd` (rad), optionally `t` (s) and `theta`
//! (rad, the measured angle; read only by the open-loop controller); other
//! columns are ignored. Output: t,cmd,phi_ref,theta_ref,velocity,acceleration,
//! active_rows,modified,braking,status, then with a controller tau,proxy
//! (and theta in closed loop). theta_ref lags cmd by two samples.
//! Exit status 0, or 2 with a message on stderr for bad options or input.

#include <algorithm>
#include <array>
#include <cerrno>
#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "arms/control/joint_controller.hpp"
#include "arms/robot/arms_gains.hpp"
#include "arms/robot/arms_joints.hpp"
#include "arms/sim/joint_plant.hpp"
#include "arms/trajectory/joint_trajectory_modifier.hpp"
#include "csv.hpp"

namespace {

constexpr int kExitError = 2;

//! Something the user can fix (bad option, bad input): printed on stderr, exit status 2.
struct UserError {
  std::string message;
};

//! The shortest text that reads back as `value` ("0.0005", "-1.9198621771937625").
std::string to_text(double value) {
  std::array<char, 32> text{};
  const auto result = std::to_chars(text.data(), text.data() + text.size(), value);
  return std::string(text.data(), result.ptr);
}

// ---------------------------------------------------------------------------
// Options

//! The command line. Limits left unset come from the joint's preset.
struct Options {
  std::string input;                           ///< empty: stdin
  std::string output;                          ///< empty: stdout
  std::string joint = "theta32";               ///< a name from arms::robot::kArmsJoints (or "wheel")
  std::optional<double> period;                ///< T, s (default 0.0005, or Tc * decimation)
  double w1 = 1.0;                             ///< QP weight, dimensionless
  double w2 = 1.0;                             ///< QP weight, dimensionless
  std::optional<double> angle_min, angle_max;  ///< rad
  std::optional<double> vel_min, vel_max;      ///< rad/s
  std::optional<double> acc_min, acc_max;      ///< rad/s^2
  std::string mode = "paper";                  ///< trajectory mode: "paper" or "no-overshoot"
  bool summary = false;                        ///< print a summary to stderr
  bool help = false;
  // The controller (--controller psmc) and the plant (--plant mock).
  std::string controller = "none";             ///< "none" or "psmc"
  std::optional<double> control_period;        ///< Tc, s
  std::optional<double> decimation;            ///< N = T / Tc (parsed as a number, checked to be a whole one)
  std::optional<double> psmc_m, psmc_b, psmc_k, psmc_l, psmc_j, psmc_h, torque_limit;  ///< eq. (4); F in Nm
  std::string hold = "linear";                 ///< "linear" or "zero-order"
  std::string plant = "none";                  ///< "none" or "mock"
  std::optional<double> plant_inertia, plant_viscous, plant_coulomb;  ///< kg m^2, Nm s/rad, Nm
  std::vector<std::string> given;              ///< the options given, without "--", in order
};

//! The default trajectory period T, s (ARMS: 0.5 ms).
constexpr double kDefaultPeriod = 0.0005;
//! The default number of controller samples per trajectory sample (ARMS: 2, Tc = 0.25 ms).
constexpr int kDefaultDecimation = 2;
//! Mock plant integration substeps per controller sample.
constexpr int kPlantSubsteps = 10;

void print_help() {
  const arms::robot::JointSpec& spec = arms::robot::arms_joint(arms::robot::Joint::kTheta32);
  const arms::JointLimits<double>& d = spec.limits;
  const arms::PsmcGains<double> g = arms::robot::arms_default_gains<double>(spec);
  std::printf(
      "Usage: arms_replay [options]\n"
      "\n"
      "Replays a joint command stream through arms::JointTrajectoryModifier: step 1\n"
      "(velocity/acceleration QP) and step 2 (angle-limit lookahead), paper eq. (1)-(3).\n"
      "The reference theta_ref lags the command by two samples.\n"
      "\n"
      "Input:  CSV with a header row and at least one data row. Column cmd (rad) is\n"
      "        required, t (s) is optional, other columns are ignored; a row has at most\n"
      "        as many fields as the header. One row per sample period T: t is copied\n"
      "        to the output, not used for timing, and must be finite and strictly\n"
      "        increasing. nan and inf in cmd are data: the modifier brakes (status 3);\n"
      "        a number beyond the range of double (1e400) is an error.\n"
      "Output: CSV t,cmd,phi_ref,theta_ref,velocity,acceleration,active_rows,modified,\n"
      "        braking,status (t from the input, or k*T; velocity rad/s and acceleration\n"
      "        rad/s^2 of theta_ref by backward differences; active_rows a bit mask;\n"
      "        status the value of arms::TrajectoryStatus).\n"
      "\n"
      "Options (--opt value or --opt=value; explicit limits override the joint's preset):\n"
      "  --input FILE         input CSV (default: stdin)\n"
      "  --output FILE        output CSV (default: stdout)\n"
      "  --joint NAME         ARMS joint preset, Table I (default: theta32);\n"
      "                       theta11..theta13, theta21..theta23, theta31..theta33,\n"
      "                       theta41, theta42, theta_w (alias wheel)\n"
      "  --T SECONDS          sample period T, s (default: 0.0005; with --controller psmc,\n"
      "                       T = Tc * decimation: see --decimation)\n"
      "  --angle-min RAD      lower angle limit, rad (default: the joint's; theta32: %g)\n"
      "  --angle-max RAD      upper angle limit, rad (default: the joint's; theta32: %g)\n"
      "  --vel-min RAD/S      lower velocity limit, rad/s (default: the joint's; theta32: %g)\n"
      "  --vel-max RAD/S      upper velocity limit, rad/s (default: the joint's; theta32: %g)\n"
      "  --acc-min RAD/S^2    lower acceleration limit, rad/s^2 (default: the joint's; theta32: %g)\n"
      "  --acc-max RAD/S^2    upper acceleration limit, rad/s^2 (default: the joint's; theta32: %g)\n"
      "  --w1 W               QP weight w1 of (e1 - e0)^2, dimensionless, > 0 (default: 1)\n"
      "  --w2 W               QP weight w2 of (e2 - e1)^2, dimensionless, > 0 (default: 1)\n"
      "  --mode MODE          trajectory mode: paper (eq. (1)-(3), the default) or no-overshoot\n"
      "                       (beyond the paper: steps and steep ramps are not overshot)\n"
      "  --summary            after processing, print a summary to stderr\n"
      "  --help               print this help and exit\n"
      "\n"
      "Controller (PSMC, paper eq. (4), after the trajectory modification; arms::JointController):\n"
      "  --controller NAME    none (default) or psmc. With psmc, each row (one trajectory\n"
      "                       sample T) runs update_reference(cmd) and then `decimation`\n"
      "                       controller samples; the columns tau (Nm) and proxy (rad) are\n"
      "                       appended, from the last controller sample of the row.\n"
      "  --Tc SECONDS         controller period Tc, s (default: 0.00025)\n"
      "  --decimation N       controller samples per trajectory sample, a whole number >= 1\n"
      "                       (default: 2). T = Tc * N must hold. Options given win over\n"
      "                       defaults; a missing one follows from the two others; with\n"
      "                       only one of --T/--Tc given, N is 2 (--T 0.001: Tc = 0.0005);\n"
      "                       with neither, T = 0.0005. T and Tc given without N: T/Tc must\n"
      "                       be a whole number. All three inconsistent: error (exit 2).\n"
      "  --psmc-M KG_M2       inertia fed forward, kg m^2 (default: the joint's; theta32: %g)\n"
      "  --psmc-B NMS/RAD     D gain, Nm s/rad (default: 3 M w, w = %g rad/s; theta32: %g)\n"
      "  --psmc-K NM/RAD      P gain, Nm/rad (default: 3 M w^2; theta32: %g)\n"
      "  --psmc-L NM/(RAD S)  I gain, Nm/(rad s) (default: M w^3; theta32: %g)\n"
      "  --psmc-J S^2         switching-function gain on beta'', s^2 (default: H^2/4; theta32: %g)\n"
      "  --psmc-H S           switching-function gain on beta', s: the recovery time constant\n"
      "                       after saturation (default: 3/w; theta32: %g)\n"
      "  --torque-limit NM    torque saturation F, Nm, > 0 (default: Table I's; theta32: %g)\n"
      "  --hold NAME          linear (default) or zero-order: how the T-rate reference is held\n"
      "                       for the Tc-rate controller (see arms/control/joint_controller.hpp)\n"
      "  Measured angle, open loop: the input column theta (rad). Every controller sample\n"
      "                       of a row uses that row's theta (with --decimation 1, one\n"
      "                       controller step per theta[k], theta_ref[k]). nan/inf in theta\n"
      "                       are data: the controller holds its last torque.\n"
      "  --plant NAME         none (default: open loop) or mock: closed loop on\n"
      "                       arms::sim::JointPlant instead (inertia, viscous and Coulomb\n"
      "                       friction, no gravity, %d integration substeps per Tc),\n"
      "                       at rest at cmd[0] clamped into the angle limits; a theta\n"
      "                       input column is then ignored, and the column theta (the angle\n"
      "                       the last controller sample of the row measured) is appended.\n"
      "  --plant-inertia KG_M2  mock plant inertia, kg m^2 (default: the joint's; theta32: %g)\n"
      "  --plant-viscous NMS/RAD  mock plant viscous friction, Nm s/rad (default: 0.05)\n"
      "  --plant-coulomb NM   mock plant Coulomb friction, Nm (default: 0.3)\n"
      "  With a controller the joint starts at rest at the first measured angle (open\n"
      "  loop: theta[0]; closed loop: the plant's start), as on the robot.\n"
      "\n"
      "Exit status: 0 on success, 2 on a bad option, invalid limits or gains, or malformed input.\n",
      d.angle_min, d.angle_max, d.velocity_min, d.velocity_max, d.acceleration_min, d.acceleration_max, g.M,
      arms::robot::kDefaultBandwidth, g.B, g.K, g.L, g.J, g.H, g.F, kPlantSubsteps, spec.inertia);
}

//! The value of a numeric option (nan and inf parse; validate() judges them).
double option_number(std::string_view option, std::string_view value) {
  double number = 0.0;
  const csv::NumberError error = csv::parse_number(value, number);  // as given: " 0.5" is no number
  if (error != csv::NumberError::kNone) {
    throw UserError{"option --" + std::string(option) + ": " + csv::printable(value) + " " + csv::to_string(error)};
  }
  return number;
}

//! The value of an option with a fixed set of values.
std::string choice(std::string_view option, std::string_view value, std::initializer_list<std::string_view> allowed) {
  std::string list;
  for (const std::string_view a : allowed) {
    if (value == a) return std::string(value);
    list += (list.empty() ? "" : ", ") + std::string(a);
  }
  throw UserError{"option --" + std::string(option) + ": \"" + std::string(value) + "\" is not one of " + list};
}

//! Parses argv; throws UserError for an unknown option or a missing or bad value.
Options parse_options(int argc, char** argv) {
  constexpr std::array<std::string_view, 2> kFlags = {"help", "summary"};
  constexpr std::array<std::string_view, 28> kWithValue = {
      "input",      "output",        "joint",         "T",          "angle-min",     "angle-max", "vel-min",
      "vel-max",    "acc-min",       "acc-max",       "w1",         "w2",            "controller", "Tc",
      "decimation", "psmc-M",        "psmc-B",        "psmc-K",     "psmc-L",        "psmc-J",     "psmc-H",
      "torque-limit", "hold",        "plant",         "plant-inertia", "plant-viscous", "plant-coulomb", "mode"};
  const auto known = [](const auto& names, std::string_view name) {
    return std::find(names.begin(), names.end(), name) != names.end();
  };
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "-h") {
      o.help = true;
      continue;
    }
    if (arg.substr(0, 2) != "--") throw UserError{"unexpected argument \"" + std::string(arg) + "\" (see --help)"};
    // "--name=value" or "--name value"
    std::string_view name = arg.substr(2);
    std::optional<std::string_view> value;
    if (const std::size_t equals = name.find('='); equals != std::string_view::npos) {
      value = name.substr(equals + 1);
      name = name.substr(0, equals);
    }
    const std::string option = "--" + std::string(name);
    if (known(kFlags, name)) {
      if (value) throw UserError{"option " + option + " takes no value"};
      (name == "help" ? o.help : o.summary) = true;
      continue;
    }
    if (!known(kWithValue, name)) throw UserError{"unknown option " + option + " (see --help)"};
    if (!value) {
      if (i + 1 == argc) throw UserError{"option " + option + " needs a value"};
      value = argv[++i];  // may start with '-': "--vel-min -2"
    }
    const std::string_view v = *value;
    o.given.emplace_back(name);
    // clang-format off
    if (name == "input")          o.input = v;
    else if (name == "output")    o.output = v;
    else if (name == "joint")     o.joint = v;
    else if (name == "T")         o.period = option_number(name, v);
    else if (name == "angle-min") o.angle_min = option_number(name, v);
    else if (name == "angle-max") o.angle_max = option_number(name, v);
    else if (name == "vel-min")   o.vel_min = option_number(name, v);
    else if (name == "vel-max")   o.vel_max = option_number(name, v);
    else if (name == "acc-min")   o.acc_min = option_number(name, v);
    else if (name == "acc-max")   o.acc_max = option_number(name, v);
    else if (name == "w1")        o.w1 = option_number(name, v);
    else if (name == "w2")        o.w2 = option_number(name, v);
    else if (name == "controller")    o.controller = choice(name, v, {"none", "psmc"});
    else if (name == "Tc")            o.control_period = option_number(name, v);
    else if (name == "decimation")    o.decimation = option_number(name, v);
    else if (name == "psmc-M")        o.psmc_m = option_number(name, v);
    else if (name == "psmc-B")        o.psmc_b = option_number(name, v);
    else if (name == "psmc-K")        o.psmc_k = option_number(name, v);
    else if (name == "psmc-L")        o.psmc_l = option_number(name, v);
    else if (name == "psmc-J")        o.psmc_j = option_number(name, v);
    else if (name == "psmc-H")        o.psmc_h = option_number(name, v);
    else if (name == "torque-limit")  o.torque_limit = option_number(name, v);
    else if (name == "hold")          o.hold = choice(name, v, {"linear", "zero-order"});
    else if (name == "plant")         o.plant = choice(name, v, {"none", "mock"});
    else if (name == "mode")          o.mode = choice(name, v, {"paper", "no-overshoot"});
    else if (name == "plant-inertia") o.plant_inertia = option_number(name, v);
    else if (name == "plant-viscous") o.plant_viscous = option_number(name, v);
    else                              o.plant_coulomb = option_number(name, v);  // "plant-coulomb", the last
    // clang-format on
  }
  return o;
}

//! The joint's preset limits with the explicit options applied on top.
arms::JointLimits<double> make_limits(const Options& o) {
  const arms::robot::JointSpec* spec = arms::robot::arms_joint(o.joint);
  if (spec == nullptr) {
    throw UserError{"option --joint: unknown joint \"" + o.joint +
                    "\" (theta11..theta13, theta21..theta23, theta31..theta33, theta41, theta42, theta_w)"};
  }
  arms::JointLimits<double> limits = spec->limits;
  limits.angle_min = o.angle_min.value_or(limits.angle_min);
  limits.angle_max = o.angle_max.value_or(limits.angle_max);
  limits.velocity_min = o.vel_min.value_or(limits.velocity_min);
  limits.velocity_max = o.vel_max.value_or(limits.velocity_max);
  limits.acceleration_min = o.acc_min.value_or(limits.acceleration_min);
  limits.acceleration_max = o.acc_max.value_or(limits.acceleration_max);
  return limits;
}

//! The options an invalid configuration is about, space separated (NaN and inf: found by value).
std::string_view options_involved(arms::ConfigError error) {
  using E = arms::ConfigError;
  switch (error) {
    case E::kAngleRangeEmpty:
      return "angle-min angle-max";
    case E::kVelocityMinNotNegative:
      return "vel-min";
    case E::kVelocityMaxNotPositive:
      return "vel-max";
    case E::kAccelerationMinNotNegative:
      return "acc-min";
    case E::kAccelerationMaxNotPositive:
      return "acc-max";
    case E::kSamplePeriodNotPositive:
      return "T";
    case E::kSamplePeriodTooSmall:
      return "T acc-min acc-max";
    case E::kWeightNotPositive:
      return "w1 w2";
    case E::kBrakingHorizonTooLong:
      return "T vel-min vel-max acc-min acc-max";
    default:
      return "";
  }
}

//! Throws UserError with the library's reason (arms::to_string) and the option values involved.
void check_configuration(const arms::JointLimits<double>& l, const arms::TrajectorySettings<double>& s) {
  const arms::ConfigError error = s.validate(l);
  if (error == arms::ConfigError::kNone) return;
  struct Field {
    std::string_view option;
    double value;
  };
  const std::array<Field, 9> fields = {{{"angle-min", l.angle_min},
                                        {"angle-max", l.angle_max},
                                        {"vel-min", l.velocity_min},
                                        {"vel-max", l.velocity_max},
                                        {"acc-min", l.acceleration_min},
                                        {"acc-max", l.acceleration_max},
                                        {"T", s.period},
                                        {"w1", s.w1},
                                        {"w2", s.w2}}};
  const std::string involved = " " + std::string(options_involved(error)) + " ";
  std::string values;
  for (const Field& f : fields) {
    bool show = involved.find(" " + std::string(f.option) + " ") != std::string::npos;
    if (error == arms::ConfigError::kNotANumber) show = std::isnan(f.value);
    if (error == arms::ConfigError::kInfiniteRate) {
      show = std::isinf(f.value) && f.option.substr(0, 5) != "angle";  // infinite angle limits are allowed
    }
    if (show) values += (values.empty() ? " (--" : ", --") + std::string(f.option) + "=" + to_text(f.value);
  }
  throw UserError{std::string("invalid limits: ") + arms::to_string(error) + (values.empty() ? "" : values + ")")};
}

// ---------------------------------------------------------------------------
// The controller and the mock plant (--controller psmc, --plant mock)

//! The periods the trajectory and the controller run at.
struct Periods {
  double trajectory = kDefaultPeriod;  ///< T, s
  double controller = kDefaultPeriod;  ///< Tc, s (T without a controller)
  int decimation = 1;                  ///< N = T / Tc
};

//! a == b to 1e-9 relative: T = Tc * N, allowing for the rounding of decimal input.
bool nearly_equal(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b)); }

//! T, Tc and N from the options (the rules are in --help). Throws UserError
//! naming the options when they contradict each other. T itself is validated
//! later with the limits (check_configuration).
Periods resolve_periods(const Options& o) {
  Periods p;
  if (o.controller != "psmc") {
    p.trajectory = p.controller = o.period.value_or(kDefaultPeriod);
    return p;
  }
  int n = kDefaultDecimation;
  if (o.decimation) {
    const double d = *o.decimation;
    if (!(d >= 1.0 && d <= 1e6 && d == std::floor(d))) {
      throw UserError{"option --decimation: \"" + to_text(d) + "\" is not a whole number from 1 to 1000000"};
    }
    n = static_cast<int>(d);
  }
  if (o.control_period && !(std::isfinite(*o.control_period) && *o.control_period > 0.0)) {
    throw UserError{"option --Tc: the controller period must be positive and finite (--Tc=" + to_text(*o.control_period) +
                    ")"};
  }
  p.decimation = n;
  if (o.period && o.control_period) {
    const double t = *o.period;
    const double tc = *o.control_period;
    if (o.decimation) {
      if (!nearly_equal(t, tc * n)) {
        throw UserError{"inconsistent periods: T must equal Tc * decimation (--T=" + to_text(t) + ", --Tc=" +
                        to_text(tc) + ", --decimation=" + std::to_string(n) + ")"};
      }
    } else {
      const double ratio = std::round(t / tc);
      if (!(ratio >= 1.0 && ratio <= 1e6 && nearly_equal(t, tc * ratio))) {
        throw UserError{"inconsistent periods: T / Tc must be a whole number, the decimation (--T=" + to_text(t) +
                        ", --Tc=" + to_text(tc) + ")"};
      }
      p.decimation = static_cast<int>(ratio);
    }
    p.trajectory = t;
    p.controller = tc;
  } else if (o.control_period) {
    p.controller = *o.control_period;
    p.trajectory = p.controller * n;
  } else {
    p.trajectory = o.period.value_or(kDefaultPeriod);
    p.controller = p.trajectory / n;
  }
  return p;
}

//! Controller and plant options without --controller psmc / --plant mock are mistakes, not no-ops.
void check_option_dependencies(const Options& o) {
  constexpr std::array<std::string_view, 11> kController = {"Tc",     "decimation", "psmc-M", "psmc-B",
                                                            "psmc-K", "psmc-L",     "psmc-J", "psmc-H",
                                                            "torque-limit", "hold", "plant"};
  constexpr std::array<std::string_view, 3> kPlant = {"plant-inertia", "plant-viscous", "plant-coulomb"};
  for (const std::string& name : o.given) {
    const bool controller = std::find(kController.begin(), kController.end(), name) != kController.end();
    if (controller && o.controller != "psmc" && !(name == "plant" && o.plant == "none")) {
      throw UserError{"option --" + name + " needs --controller psmc"};
    }
    if (std::find(kPlant.begin(), kPlant.end(), name) != kPlant.end() && o.plant != "mock") {
      throw UserError{"option --" + name + " needs --plant mock"};
    }
  }
}

//! One option and its value, for error messages.
struct Field {
  std::string_view option;
  double value;
};

//! " (--a=1, --b=2)" for the fields `show` selects, or "".
template <std::size_t Count, typename Show>
std::string shown(const std::array<Field, Count>& fields, Show show) {
  std::string values;
  for (const Field& f : fields) {
    if (show(f)) values += (values.empty() ? " (--" : ", --") + std::string(f.option) + "=" + to_text(f.value);
  }
  return values.empty() ? values : values + ")";
}

//! The joint preset's default gains (arms_default_gains) with the options on top, validated at Tc.
arms::PsmcGains<double> make_gains(const Options& o, const arms::robot::JointSpec& spec, double tc) {
  arms::PsmcGains<double> g = arms::robot::arms_default_gains<double>(spec);
  g.M = o.psmc_m.value_or(g.M);
  g.B = o.psmc_b.value_or(g.B);
  g.K = o.psmc_k.value_or(g.K);
  g.L = o.psmc_l.value_or(g.L);
  g.J = o.psmc_j.value_or(g.J);
  g.H = o.psmc_h.value_or(g.H);
  g.F = o.torque_limit.value_or(g.F);
  const arms::PsmcConfigError error = g.validate(tc);
  if (error == arms::PsmcConfigError::kNone) return g;
  using E = arms::PsmcConfigError;
  const std::array<Field, 8> fields = {{{"psmc-M", g.M},
                                        {"psmc-B", g.B},
                                        {"psmc-K", g.K},
                                        {"psmc-L", g.L},
                                        {"psmc-J", g.J},
                                        {"psmc-H", g.H},
                                        {"torque-limit", g.F},
                                        {"Tc", tc}}};
  const auto among = [](const Field& f, std::initializer_list<std::string_view> names) {
    return std::find(names.begin(), names.end(), f.option) != names.end();
  };
  const std::string values = shown(fields, [&](const Field& f) {
    switch (error) {
      case E::kNotANumber: return std::isnan(f.value);
      case E::kInfiniteGain: return std::isinf(f.value) && f.option.substr(0, 4) == "psmc";
      case E::kNegativeGain: return f.value < 0.0 && f.option.substr(0, 4) == "psmc";
      case E::kTorqueLimitNotPositive: return f.option == "torque-limit";
      case E::kPidCoefficientNotPositive:
      case E::kPidCoefficientInfinite: return among(f, {"psmc-M", "psmc-B", "psmc-K", "psmc-L", "Tc"});
      case E::kSwitchingCoefficientInvalid: return among(f, {"psmc-J", "psmc-H", "Tc"});
      default: return f.option == "Tc";
    }
  });
  throw UserError{std::string("invalid controller gains: ") + arms::to_string(error) + values};
}

//! The mock plant (no gravity, no wall) with the options on top, validated.
arms::sim::JointPlantParams<double> make_plant(const Options& o, const arms::robot::JointSpec& spec, double tc) {
  arms::sim::JointPlantParams<double> p;
  p.inertia = o.plant_inertia.value_or(spec.inertia);
  p.viscous = o.plant_viscous.value_or(p.viscous);
  p.coulomb = o.plant_coulomb.value_or(p.coulomb);
  p.wall_stiffness = 0.0;  // the replay has no contact
  p.wall_damping = 0.0;
  p.dt = tc;
  p.substeps = kPlantSubsteps;
  const arms::sim::PlantError error = p.validate();
  if (error == arms::sim::PlantError::kNone) return p;
  using E = arms::sim::PlantError;
  const std::array<Field, 4> fields = {
      {{"plant-inertia", p.inertia}, {"plant-viscous", p.viscous}, {"plant-coulomb", p.coulomb}, {"Tc", tc}}};
  const std::string values = shown(fields, [&](const Field& f) {
    switch (error) {
      case E::kNotFinite: return !std::isfinite(f.value);
      case E::kInertiaNotPositive: return f.option == "plant-inertia";
      case E::kNegativeParameter: return f.value < 0.0;
      default: return f.option == "Tc";
    }
  });
  throw UserError{std::string("invalid mock plant: ") + arms::sim::to_string(error) + values};
}

//! What runs after the trajectory modification.
struct ControllerSetup {
  bool enabled = false;                       ///< --controller psmc
  bool closed_loop = false;                   ///< --plant mock
  arms::JointControllerConfig<double> joint;  ///< limits, T, gains, N, hold
  arms::sim::JointPlantParams<double> plant;  ///< closed loop only
};

ControllerSetup make_controller(const Options& o, const arms::JointLimits<double>& limits,
                                const arms::TrajectorySettings<double>& settings, const Periods& periods) {
  ControllerSetup c;
  if (o.controller != "psmc") return c;
  const arms::robot::JointSpec& spec = *arms::robot::arms_joint(o.joint);  // make_limits() checked the name
  c.enabled = true;
  c.joint.limits = limits;
  c.joint.trajectory = settings;
  c.joint.decimation = periods.decimation;
  c.joint.hold = o.hold == "zero-order" ? arms::ReferenceHold::kZeroOrder : arms::ReferenceHold::kLinear;
  c.joint.gains = make_gains(o, spec, periods.controller);
  if (o.plant == "mock") {
    c.closed_loop = true;
    c.plant = make_plant(o, spec, c.joint.controller_period());
  }
  return c;
}

// ---------------------------------------------------------------------------
// Input

//! Where the columns are, from the header row.
struct Header {
  std::vector<std::string> names;
  std::size_t cmd = 0;
  std::optional<std::size_t> t;
  std::optional<std::size_t> theta;  ///< the measured angle (open-loop controller)
};

Header parse_header(std::string_view line, std::size_t line_number) {
  if (line.substr(0, 3) == "\xEF\xBB\xBF") line.remove_prefix(3);  // a UTF-8 byte order mark
  Header header;
  std::optional<std::size_t> cmd;
  for (std::size_t begin = 0;;) {
    const std::size_t comma = line.find(',', begin);
    const std::string_view name = csv::trim(line.substr(begin, comma - begin));
    if (name == "cmd" && !cmd) cmd = header.names.size();
    if (name == "t" && !header.t) header.t = header.names.size();
    if (name == "theta" && !header.theta) header.theta = header.names.size();
    header.names.emplace_back(name);
    if (comma == std::string_view::npos) break;
    begin = comma + 1;
  }
  if (!cmd) throw UserError{"line " + std::to_string(line_number) + ": the header has no column named \"cmd\""};
  header.cmd = *cmd;
  return header;
}

//! The numbers of one data row.
struct Row {
  double t = 0.0;      ///< s (when the input has a t column)
  double cmd = 0.0;    ///< rad, may be nan or inf
  double theta = 0.0;  ///< rad, may be nan or inf (read only when `read_theta`)
};

Row parse_row(std::string_view line, std::size_t line_number, const Header& header, bool read_theta) {
  const auto fail = [&](std::size_t column, const std::string& what) {
    return UserError{"line " + std::to_string(line_number) + ", field \"" + header.names[column] + "\": " + what};
  };
  Row row;
  std::size_t column = 0;
  for (std::size_t begin = 0;; ++column) {
    const std::size_t comma = line.find(',', begin);
    if (column == header.names.size()) {
      // More fields than the header names: a decimal comma ("0,1,5" under "t,cmd") or a
      // shifted row would otherwise be misread silently.
      std::size_t fields = column + 1;
      for (std::size_t c = comma; c != std::string_view::npos; c = line.find(',', c + 1)) ++fields;
      throw UserError{"line " + std::to_string(line_number) + ": " + std::to_string(fields) +
                      " fields, the header has " + std::to_string(header.names.size()) +
                      " (a decimal comma? the separator is ',' and the decimal point '.')"};
    }
    const std::string_view field = csv::trim(line.substr(begin, comma - begin));
    const bool theta = read_theta && column == header.theta;
    if (column == header.cmd || column == header.t || theta) {
      double& value = column == header.cmd ? row.cmd : (theta ? row.theta : row.t);
      const csv::NumberError error = csv::parse_number(field, value);
      if (error == csv::NumberError::kEmpty) throw fail(column, "empty");
      if (error != csv::NumberError::kNone) throw fail(column, csv::printable(field) + " " + csv::to_string(error));
    }
    if (comma == std::string_view::npos) break;
    begin = comma + 1;
  }
  if (column + 1 < header.names.size()) {
    throw fail(column + 1, "missing (the row has " + std::to_string(column + 1) + " of " +
                               std::to_string(header.names.size()) + " fields)");
  }
  return row;
}

// ---------------------------------------------------------------------------
// Summary

//! Counts and extremes for --summary.
class Summary {
 public:
  Summary(const arms::JointLimits<double>& limits, double period) : limits_(limits), period_(period) {}

  void add(double cmd, const arms::TrajectorySample<double>& s) {
    ++samples_;
    if (s.modified) ++modified_;
    if (s.braking) ++braking_;
    if (!std::isfinite(cmd)) ++non_finite_;
    // Command rates by backward differences over finite samples only.
    if (samples_ >= 2 && std::isfinite(cmd) && std::isfinite(cmd1_)) {
      cmd_velocity_ = std::max(cmd_velocity_, std::abs(cmd - cmd1_) / period_);
      if (samples_ >= 3 && std::isfinite(cmd2_)) {
        cmd_acceleration_ = std::max(cmd_acceleration_, std::abs(cmd - 2 * cmd1_ + cmd2_) / (period_ * period_));
      }
    }
    cmd2_ = cmd1_;
    cmd1_ = cmd;
    ref_velocity_ = std::max(ref_velocity_, std::abs(s.velocity));
    ref_acceleration_ = std::max(ref_acceleration_, std::abs(s.acceleration));
    // (I1)-(I3) (docs/design.md), to rounding: 16 ulp of the angle scale,
    // divided by T for a velocity and by T^2 for an acceleration.
    const double tolerance = 16 * DBL_EPSILON * std::max(1.0, std::abs(s.theta_ref));
    const double t = period_;
    inside_ = inside_ && std::isfinite(s.theta_ref) &&
              within(s.theta_ref, limits_.angle_min, limits_.angle_max, tolerance) &&
              within(s.velocity, limits_.velocity_min, limits_.velocity_max, tolerance / t) &&
              within(s.acceleration, limits_.acceleration_min, limits_.acceleration_max, tolerance / (t * t));
  }

  //! One controller sample (with --controller psmc).
  void add_control(const arms::PsmcSample<double>& s) {
    ++control_samples_;
    if (s.saturated) ++saturated_;
    if (s.status != arms::PsmcStatus::kOk) ++control_not_ok_;
    torque_max_ = std::max(torque_max_, std::abs(s.tau));
  }

  //! The tracking error at the end of a closed-loop row, rad.
  void add_tracking(double error) { last_error_ = error; }

  void set_controller(const ControllerSetup& c) { controller_ = c; }

  void print(std::string_view joint) const {
    const arms::JointLimits<double>& l = limits_;
    std::fprintf(stderr,
                 "arms_replay summary (joint %.*s, T = %g s)\n"
                 "  samples:             %zu\n"
                 "  modified by step 1:  %zu\n"
                 "  braking engaged:     %zu\n"
                 "  non-finite commands: %zu\n"
                 "  limits:    angle [%g, %g] rad, velocity [%g, %g] rad/s, acceleration [%g, %g] rad/s^2\n"
                 "  cmd:       max |velocity| %g rad/s, max |acceleration| %g rad/s^2 (finite samples)\n"
                 "  theta_ref: max |velocity| %g rad/s, max |acceleration| %g rad/s^2\n"
                 "  theta_ref inside all limits: %s\n",
                 static_cast<int>(joint.size()), joint.data(), period_, samples_, modified_, braking_, non_finite_,
                 l.angle_min, l.angle_max, l.velocity_min, l.velocity_max, l.acceleration_min, l.acceleration_max,
                 cmd_velocity_, cmd_acceleration_, ref_velocity_, ref_acceleration_, inside_ ? "yes" : "NO");
    if (!controller_.enabled) return;
    const arms::PsmcGains<double>& g = controller_.joint.gains;
    std::fprintf(stderr,
                 "  controller:          PSMC, Tc = %g s, decimation %d, %s hold, %s\n"
                 "  gains:               M %g, B %g, K %g, L %g, J %g, H %g, F %g Nm\n"
                 "  controller samples:  %zu (saturated %zu, status not ok %zu)\n"
                 "  max |tau|:           %g Nm (limit %g Nm)\n",
                 controller_.joint.controller_period(), controller_.joint.decimation,
                 controller_.joint.hold == arms::ReferenceHold::kLinear ? "linear" : "zero-order",
                 controller_.closed_loop ? "closed loop on the mock plant" : "open loop on the input's theta", g.M, g.B,
                 g.K, g.L, g.J, g.H, g.F, control_samples_, saturated_, control_not_ok_, torque_max_, g.F);
    if (controller_.closed_loop) {
      const arms::sim::JointPlantParams<double>& p = controller_.plant;
      std::fprintf(stderr,
                   "  mock plant:          inertia %g kg m^2, viscous %g Nm s/rad, Coulomb %g Nm, %d substeps per Tc\n"
                   "  final theta - theta_ref: %g rad\n",
                   p.inertia, p.viscous, p.coulomb, p.substeps, last_error_);
    }
  }

 private:
  static bool within(double value, double low, double high, double tolerance) {
    return value >= low - tolerance && value <= high + tolerance;
  }

  arms::JointLimits<double> limits_;
  double period_;
  std::size_t samples_ = 0, modified_ = 0, braking_ = 0, non_finite_ = 0;
  double cmd1_ = 0.0, cmd2_ = 0.0;  // cmd[k-1], cmd[k-2]
  double cmd_velocity_ = 0.0, cmd_acceleration_ = 0.0;
  double ref_velocity_ = 0.0, ref_acceleration_ = 0.0;
  bool inside_ = true;
  ControllerSetup controller_{};
  std::size_t control_samples_ = 0, saturated_ = 0, control_not_ok_ = 0;
  double torque_max_ = 0.0, last_error_ = 0.0;
};

// ---------------------------------------------------------------------------
// The replay

//! Opens `path` ("" means the standard stream); closes it at the end of the scope.
class File {
 public:
  File(const std::string& path, const char* mode, std::FILE* standard)
      : file_(path.empty() ? standard : std::fopen(path.c_str(), mode)), owned_(!path.empty()) {
    if (file_ == nullptr) throw UserError{"cannot open \"" + path + "\": " + std::strerror(errno)};
  }
  File(const File&) = delete;
  File& operator=(const File&) = delete;
  ~File() {
    if (owned_) std::fclose(file_);
  }
  [[nodiscard]] std::FILE* get() const { return file_; }

 private:
  std::FILE* file_;
  bool owned_;
};

//! The header, then one output row per input row. Errors name the line and field.
void replay_rows(const arms::JointLimits<double>& limits, const arms::TrajectorySettings<double>& settings,
                 const ControllerSetup& control, csv::LineReader& reader, csv::Writer& writer, Summary& summary) {
  std::string_view line;
  std::size_t line_number = 0;
  // The header is the first line that is not blank.
  bool have_header = false;
  while (!have_header && reader.next(line)) {
    ++line_number;
    have_header = !csv::trim(line).empty();
  }
  if (!have_header && reader.failed()) {
    throw UserError{"line " + std::to_string(line_number + 1) + ": read error: " + reader.error()};
  }
  if (!have_header) throw UserError{"line 1: empty input, expected a header row with a column \"cmd\""};
  const Header header = parse_header(line, line_number);
  const bool open_loop = control.enabled && !control.closed_loop;
  if (open_loop && !header.theta) {
    throw UserError{"line " + std::to_string(line_number) +
                    ": --controller psmc needs the measured angle: a column \"theta\" in the input (open loop) "
                    "or --plant mock (closed loop)"};
  }
  // The output header goes out with the first data row: an input without data rows is an error
  // (exit 2) with nothing written.
  const auto write_header = [&] {
    writer.text("t,cmd,phi_ref,theta_ref,velocity,acceleration,active_rows,modified,braking,status");
    writer.text(control.enabled ? (control.closed_loop ? ",tau,proxy,theta\n" : ",tau,proxy\n") : "\n");
  };

  // Built at the first sample: the joint starts at rest at cmd[0] clamped into
  // the angle limits (0 when cmd[0] is not finite). With a controller, at
  // rest at the first measured angle: the plant starts where the plain replay
  // would, an open-loop replay at theta[0] (cmd[0] when theta[0] is not finite).
  std::optional<arms::JointTrajectoryModifier<double>> joint;
  std::optional<arms::JointController<double>> controller;
  std::optional<arms::sim::JointPlant<double>> plant;
  double previous_t = 0.0;
  std::size_t k = 0;
  while (reader.next(line)) {
    ++line_number;
    if (csv::trim(line).empty()) continue;
    const Row row = parse_row(line, line_number, header, open_loop);
    const bool first = !joint && !controller;
    if (header.t) {
      // The t column is copied to the output, never used for timing (one row is one period T),
      // but a time column that is not finite and strictly increasing is a broken log.
      if (!std::isfinite(row.t)) {
        throw UserError{"line " + std::to_string(line_number) + ", field \"t\": " + to_text(row.t) +
                        " is not a finite time"};
      }
      if (!first && !(row.t > previous_t)) {
        throw UserError{"line " + std::to_string(line_number) + ", field \"t\": " + to_text(row.t) +
                        " does not increase (the previous row's t is " + to_text(previous_t) + ")"};
      }
      previous_t = row.t;
    }
    if (first) write_header();
    const double start = std::clamp(std::isfinite(row.cmd) ? row.cmd : 0.0, limits.angle_min, limits.angle_max);
    if (first && !control.enabled) joint.emplace(limits, settings, start);
    if (first && control.enabled) {
      const double measured = open_loop && std::isfinite(row.theta) ? row.theta : start;
      controller.emplace(control.joint, measured);
      if (control.closed_loop) plant.emplace(control.plant, measured);
    }
    // theta_ref[k] = cmd[k-2] when within limits
    const arms::TrajectorySample<double> s = controller ? controller->update_reference(row.cmd) : joint->step(row.cmd);
    arms::PsmcSample<double> out{};
    double measured = row.theta;
    for (int i = 0; controller && i < control.joint.decimation; ++i) {
      if (plant) measured = plant->angle();  // the encoder, at the start of each controller period
      out = controller->control(measured);
      if (plant) plant->step(out.tau);
      summary.add_control(out);
    }

    writer.field(header.t ? row.t : static_cast<double>(k) * settings.period);
    writer.field(row.cmd);
    writer.field(s.phi_ref);
    writer.field(s.theta_ref);
    writer.field(s.velocity);
    writer.field(s.acceleration);
    writer.field(s.active_rows);
    writer.field(s.modified ? 1U : 0U);
    writer.field(s.braking ? 1U : 0U);
    writer.field(static_cast<std::uint32_t>(s.status));
    if (controller) {
      writer.field(out.tau);
      writer.field(out.proxy);
      if (plant) {
        writer.field(measured);
        summary.add_tracking(measured - s.theta_ref);
      }
    }
    writer.end_row();
    summary.add(row.cmd, s);
    ++k;
  }
  if (reader.failed()) {
    throw UserError{"line " + std::to_string(line_number + 1) + ": read error: " + reader.error()};
  }
  if (k == 0) {
    throw UserError{"line " + std::to_string(line_number) + ": no data rows after the header (one row per sample)"};
  }
}

//! Reads commands from `in`, writes one row per sample to `out`.
//! `source` names the input in error messages ("data.csv: line 7, field ...").
void replay(const arms::JointLimits<double>& limits, const arms::TrajectorySettings<double>& settings,
            const ControllerSetup& control, std::FILE* in, std::string_view source, std::FILE* out, Summary& summary) {
  csv::LineReader reader(in);
  csv::Writer writer(out);  // flushes the rows already written, also on an error
  try {
    replay_rows(limits, settings, control, reader, writer, summary);
  } catch (const UserError& error) {
    throw UserError{std::string(source) + ": " + error.message};
  }
  if (!writer.flush()) throw UserError{"error writing the output"};
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options options = parse_options(argc, argv);
    if (options.help) {
      print_help();
      return 0;
    }
    check_option_dependencies(options);
    const arms::JointLimits<double> limits = make_limits(options);
    const Periods periods = resolve_periods(options);
    const arms::TrajectorySettings<double> settings{
        periods.trajectory, options.w1, options.w2,
        options.mode == "no-overshoot" ? arms::TrajectoryMode::kNoOvershoot : arms::TrajectoryMode::kPaper};
    check_configuration(limits, settings);
    const ControllerSetup control = make_controller(options, limits, settings, periods);

    const File in(options.input, "rb", stdin);
    const File out(options.output, "wb", stdout);
    Summary summary(limits, settings.period);
    summary.set_controller(control);
    replay(limits, settings, control, in.get(), options.input.empty() ? "<stdin>" : options.input, out.get(),
           summary);
    if (options.summary) summary.print(options.joint);
    return 0;
  } catch (const UserError& error) {
    std::fprintf(stderr, "arms_replay: %s\n", error.message.c_str());
    return kExitError;
  }
}
