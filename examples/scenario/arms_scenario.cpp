// SPDX-License-Identifier: MIT
// arms_scenario: writes the scenario CSV of one of the motion generators
// (arms/motion/generators.hpp) to stdout, or checks a scenario file.
//
//   arms_scenario NAME [--option value ...]   NAME: stand-up stand-down drive walk drive-grasp pick-bag demo
//   arms_scenario --check FILE                 parse FILE and sample it every 0.5 ms through each arm's IK
//   arms_scenario --help
//
// Exit status: 0 ok, 1 the generator or the check failed (message on stderr), 2 bad usage or a
// malformed file (line and field on stderr).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <string_view>
#include <vector>

#include "arms/kinematics.hpp"
#include "arms/motion.hpp"
#include "../replay/csv.hpp"

namespace {

using namespace arms;

struct Option {
  std::string name;  // without the leading "--"
  double* value;
  const char* unit;
  const char* help;
};

struct Command {
  std::string name;
  const char* help;
  std::vector<Option> options;
};

struct Settings {
  motion::StandParameters stand;
  motion::DriveParameters drive;
  motion::WalkParameters walk;
  motion::DriveGraspParameters grasp;
  motion::PickBagParameters bag;
  double walk_cycles = 3.0;
};

void add_stance(std::vector<Option>& o, motion::Stance& s) {
  o.push_back({"height", &s.height, "m", "torso height at home (passive wheels down)"});
  o.push_back({"wheel-x", &s.wheel_x, "m", "Arm 1's wheel contact ahead of the torso origin"});
  o.push_back({"foot-x", &s.foot_x, "m", "feet x in the torso frame"});
  o.push_back({"foot-y", &s.foot_y, "m", "feet |y| in the torso frame"});
}

std::vector<Command> commands(Settings& s) {
  std::vector<Command> c;
  {
    Command stand{"stand-up", "torso up on Arms 1-3, contacts fixed", {}};
    add_stance(stand.options, s.stand.stance);
    stand.options.push_back({"raised-height", &s.stand.raised_height, "m", "torso height standing"});
    stand.options.push_back({"duration", &s.stand.duration, "s", "time to stand up"});
    c.push_back(stand);
    stand.name = "stand-down";
    stand.help = "torso down on Arms 1-3, contacts fixed";
    stand.options.back().help = "time to stand down";  // the same field, s.stand.duration
    c.push_back(stand);
  }
  {
    Command d{"drive", "wheeled driving, Arms 2 and 3 lifted", {}};
    add_stance(d.options, s.drive.stance);
    d.options.push_back({"v", &s.drive.v, "m/s", "forward speed"});
    d.options.push_back({"omega", &s.drive.omega, "rad/s", "yaw rate"});
    d.options.push_back({"cruise-time", &s.drive.cruise_time, "s", "time at full speed"});
    d.options.push_back({"ramp-time", &s.drive.ramp_time, "s", "speed-up and slow-down"});
    d.options.push_back({"steer-time", &s.drive.steer_time, "s", "steering in and out"});
    d.options.push_back({"lift-time", &s.drive.lift_time, "s", "lifting and lowering the feet"});
    c.push_back(d);
  }
  {
    Command w{"walk", "wheeled-legged tripedal walking", {}};
    add_stance(w.options, s.walk.stance);
    w.options.push_back({"step-length", &s.walk.step_length, "m", "footprint to footprint of one foot (= v period)"});
    w.options.push_back({"step-height", &s.walk.step_height, "m", "swing apex above the ground"});
    w.options.push_back({"period", &s.walk.period, "s", "gait cycle of one leg"});
    w.options.push_back({"duty", &s.walk.duty, "1", "stance fraction, 0.55..0.95"});
    w.options.push_back({"cycles", &s.walk_cycles, "1", "steps of each leg, 1..100"});
    w.options.push_back({"omega", &s.walk.omega, "rad/s", "yaw rate"});
    w.options.push_back({"ramp-time", &s.walk.ramp_time, "s", "speed-up and slow-down"});
    w.options.push_back({"steer-time", &s.walk.steer_time, "s", "steering in and out"});
    c.push_back(w);
  }
  {
    Command g{"drive-grasp", "grasp an object with Arms 2, 3 (Arm 4 points at it), drive, put it down", {}};
    add_stance(g.options, s.grasp.stance);
    g.options.push_back({"object-x", &s.grasp.object.x(), "m", "object centre x, torso frame"});
    g.options.push_back({"object-z", &s.grasp.object.z(), "m", "object centre z, torso frame"});
    g.options.push_back({"half-width", &s.grasp.half_width, "m", "half the object's width"});
    g.options.push_back({"v", &s.grasp.v, "m/s", "forward speed"});
    g.options.push_back({"omega", &s.grasp.omega, "rad/s", "yaw rate"});
    g.options.push_back({"cruise-time", &s.grasp.cruise_time, "s", "time at full speed"});
    c.push_back(g);
  }
  {
    Command b{"pick-bag", "raise the torso, pick a bag with Arm 4, lower the torso holding it", {}};
    add_stance(b.options, s.bag.stance);
    b.options.push_back({"raised-height", &s.bag.raised_height, "m", "torso height standing"});
    b.options.push_back({"stand-time", &s.bag.stand_time, "s", "raising, and lowering"});
    b.options.push_back({"grasp-pitch", &s.bag.grasp.y(), "rad", "Arm 4's theta42 at the handle"});
    b.options.push_back({"approach-pitch", &s.bag.approach.y(), "rad", "Arm 4's theta42 above the handle"});
    b.options.push_back({"lift-pitch", &s.bag.lifted.y(), "rad", "Arm 4's theta42 holding the bag up"});
    b.options.push_back({"yaw", &s.bag.grasp.x(), "rad", "Arm 4's theta41 at the handle (approach and lift too)"});
    c.push_back(b);
  }
  c.push_back({"demo", "stand up, stand down, walk 3 cycles, drive a left arc (0.5 s holds)", {}});
  return c;
}

void usage(std::ostream& out) {
  Settings s;
  out << "usage: arms_scenario NAME [--option value ...]   (scenario CSV on stdout)\n"
         "       arms_scenario --check FILE                 (parse FILE, sample it every 0.5 ms through each\n"
         "                                                   arm's IK; line/field of the first error;\n"
         "                                                   scenarios up to 3600 s, longer ones: exit 2)\n"
         "Names and options (defaults in brackets):\n";
  for (const Command& c : commands(s)) {
    out << "  " << c.name << ": " << c.help << "\n";
    for (const Option& o : c.options) {
      out << "      --" << o.name << " " << o.unit << "  " << o.help << " [" << *o.value << "]\n";
    }
  }
  out << "Exit status: 0 ok, 1 generator or check failed, 2 bad usage or malformed file.\n";
}

//! The longest scenario --check samples, s (7.2 million samples of 0.5 ms, a few seconds).
constexpr double kCheckMaxDuration = 3600.0;

// Samples the scenario every 0.5 ms through each arm's IK (tracking from motion::nominal_joints()).
int check(const char* path) {
  // A directory opens as a stream but fails on the first read (and the parser's stream would
  // throw): refuse anything that is not a regular file first.
  std::error_code error;
  if (std::filesystem::exists(path, error) && !std::filesystem::is_regular_file(path, error)) {
    std::cerr << "arms_scenario: cannot read " << path << ": not a regular file\n";
    return 2;
  }
  std::ifstream in(path);
  if (!in) {
    std::cerr << "arms_scenario: cannot open " << path << "\n";
    return 2;
  }
  motion::Scenario scenario;
  const motion::ParseResult r = motion::parse_scenario(in, scenario);
  if (!r.ok()) {
    std::cerr << path << ": " << r.message() << "\n";
    return 2;
  }
  const auto body = robot::arms_whole_body<double>();
  const kinematics::WheelArmd a1(body.arm1);
  const kinematics::LegArmd a2(body.arm2), a3(body.arm3);
  const kinematics::PanTiltArmd a4(body.arm4);
  const auto qn = motion::nominal_joints();
  Eigen::Vector3d q1 = qn.segment<3>(0), q2 = qn.segment<3>(3), q3 = qn.segment<3>(6);
  Eigen::Vector2d q4 = qn.segment<2>(9);
  motion::Samplerd sampler(scenario);
  const double dt = 0.0005;
  const double rate_max = robot::arms_joint(robot::Joint::kTheta11).limits.velocity_max;
  const double wheel_max = robot::arms_joint(robot::Joint::kWheel).limits.velocity_max;
  double worst_rate = 0.0, worst_wheel = 0.0;
  // The check samples every dt: its cost is bounded by refusing what it cannot sample in a few
  // seconds (about 0.5 us per sample), before converting the count (a double beyond `long` would
  // be undefined behaviour).
  if (!(scenario.duration() <= kCheckMaxDuration) || !std::isfinite(scenario.start_time())) {
    std::cerr << path << ": the scenario lasts " << scenario.duration() << " s; --check samples at most "
              << kCheckMaxDuration << " s (" << kCheckMaxDuration / dt << " samples): split it\n";
    return 2;
  }
  const long n = static_cast<long>(std::floor(scenario.duration() / dt)) + 1;
  for (long i = 0; i < n; ++i) {
    const double t = scenario.start_time() + static_cast<double>(i) * dt;
    const auto sample = sampler.sample(t);
    const auto r1 = a1.ik(sample.command.arm1, q1);
    const auto r2 = a2.ik(sample.command.arm2, q2);
    const auto r3 = a3.ik(sample.command.arm3, q3);
    const auto r4 = a4.ik(sample.command.arm4, q4);
    const kinematics::IkStatus st[4] = {r1.status, r2.status, r3.status, r4.status};
    for (int a = 0; a < 4; ++a) {
      if (st[a] != kinematics::IkStatus::kOk) {
        std::cerr << path << ": t = " << t << " s: Arm " << a + 1 << " " << kinematics::to_string(st[a]) << "\n";
        return 1;
      }
    }
    if (i > 0) {
      const double rate = std::max(std::max((r1.q - q1).cwiseAbs().maxCoeff(), (r2.q - q2).cwiseAbs().maxCoeff()),
                                   std::max((r3.q - q3).cwiseAbs().maxCoeff(), (r4.q - q4).cwiseAbs().maxCoeff())) / dt;
      worst_rate = std::max(worst_rate, rate);
    }
    worst_wheel = std::max(worst_wheel, std::fabs(sample.wheel_rate));
    q1 = r1.q;
    q2 = r2.q;
    q3 = r3.q;
    q4 = r4.q;
  }
  std::cout << path << ": ok, " << scenario.size() << " keyframes, " << scenario.duration() << " s, max joint rate "
            << worst_rate << " rad/s, max wheel rate " << worst_wheel << " rad/s\n";
  if (worst_rate > rate_max || worst_wheel > wheel_max) {
    std::cerr << path << ": a rate exceeds Table I (" << rate_max << ", " << wheel_max << " rad/s)\n";
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "arms_scenario: missing NAME (a generator, see below) or --check FILE\n\n";
    usage(std::cerr);
    return 2;
  }
  const std::string_view first = argv[1];
  if (first == "--help" || first == "-h") {
    usage(std::cout);
    return 0;
  }
  if (first == "--check") {
    if (argc != 3) {
      std::cerr << "arms_scenario: --check takes one FILE\n";
      return 2;
    }
    return check(argv[2]);
  }
  Settings defaults;
  const std::vector<Command> all = commands(defaults);
  const Command* command = nullptr;
  for (const Command& c : all) {
    if (c.name == first) command = &c;
  }
  if (command == nullptr) {
    std::cerr << "arms_scenario: unknown name '" << first << "' (see --help)\n";
    return 2;
  }
  const std::string& name = command->name;
  struct Given {
    std::string option;  // without "--"
    std::string text;    // as typed
    double value;
  };
  std::vector<Given> given;
  std::string invocation = "arms_scenario " + name;
  for (int i = 2; i < argc; i += 2) {
    const std::string_view arg = argv[i];
    const Option* option = nullptr;
    if (arg.size() > 2 && arg.substr(0, 2) == "--") {
      for (const Option& o : command->options) {
        if (o.name == arg.substr(2)) option = &o;
      }
    }
    if (option == nullptr) {
      std::cerr << "arms_scenario: unknown option '" << arg << "' for " << name << " (see --help)\n";
      return 2;
    }
    if (i + 1 >= argc) {
      std::cerr << "arms_scenario: " << arg << " needs a value\n";
      return 2;
    }
    double value = 0.0;
    if (csv::parse_number(argv[i + 1], value) != csv::NumberError::kNone || !std::isfinite(value)) {
      std::cerr << "arms_scenario: " << arg << " needs a finite number, got " << csv::printable(argv[i + 1]) << "\n";
      return 2;
    }
    if (option->name == "cycles" && !(std::fabs(value) < 1e9 && value == std::floor(value))) {
      std::cerr << "arms_scenario: --cycles needs an integer, got " << csv::printable(argv[i + 1]) << "\n";
      return 2;
    }
    given.push_back({option->name, argv[i + 1], value});
    invocation += " ";
    invocation += arg;
    invocation += " ";
    invocation += argv[i + 1];
  }
  // The generator with the given options, except given[skip] (left at its default).
  const auto generate = [&](std::size_t skip) {
    Settings s;
    std::vector<Command> mine = commands(s);
    for (std::size_t k = 0; k < given.size(); ++k) {
      if (k == skip) continue;
      for (const Command& c : mine) {
        if (c.name != name) continue;
        for (const Option& o : c.options) {
          if (o.name == given[k].option) *o.value = given[k].value;
        }
      }
    }
    s.walk.cycles = static_cast<int>(s.walk_cycles);  // an integer below 1e9: checked above
    if (name == "stand-up") return motion::stand_up(s.stand);
    if (name == "stand-down") return motion::stand_down(s.stand);
    if (name == "drive") return motion::drive(s.drive);
    if (name == "walk") return motion::walk(s.walk);
    if (name == "drive-grasp") return motion::drive_grasp(s.grasp);
    if (name == "pick-bag") {
      s.bag.approach.x() = s.bag.grasp.x();
      s.bag.lifted.x() = s.bag.grasp.x();
      return motion::pick_bag(s.bag);
    }
    return motion::demo();
  };
  const motion::Generated g = generate(given.size());
  if (!g.ok()) {
    // Which option is it? The one whose default makes the generator succeed; its constraint is
    // the part of the message that names its field ("cycles in 1..100").
    if (g.status == motion::GeneratorStatus::kInvalidParameters) {
      for (std::size_t k = 0; k < given.size(); ++k) {
        if (!generate(k).ok()) continue;
        std::string field = given[k].option;
        for (char& c : field) c = c == '-' ? '_' : c;
        std::string constraint;
        const std::string& m = g.message;
        for (std::size_t b = m.find(": ") == std::string::npos ? 0 : m.find(": ") + 2; b < m.size();) {
          const std::size_t e = std::min(m.find("; ", b), m.size());
          const std::string part = m.substr(b, e - b);
          if (constraint.empty() && part.find(field) != std::string::npos) constraint = part;
          b = e + 2;
        }
        std::cerr << "arms_scenario: " << name << ": --" << given[k].option << " " << given[k].text
                  << " is out of range" << (constraint.empty() ? "" : " (" + constraint + ")") << "\n";
        return 1;
      }
    }
    std::cerr << "arms_scenario: " << name << ": " << motion::to_string(g.status) << ": " << g.message << "\n";
    return 1;
  }
  motion::write_scenario(std::cout, g.scenario,
                         "ARMS motion scenario (docs/motion.md), " + std::to_string(g.scenario.size()) +
                             " keyframes, " + std::to_string(g.scenario.duration()) + " s.\nRegenerate: " + invocation);
  return std::cout.good() ? 0 : 1;
}
