// SPDX-License-Identifier: MIT
// arms_sim: the whole ARMS robot in MuJoCo, closed loop through the library's controller
// (docs/simulation.md).
//
//   arms_sim --experiment NAME --output-dir DIR [--duration S] [--mass-scale X] [--payload-kg X]
//            [--friction MU] [--trajectory-mode paper|no-overshoot] [--seed N] [--slope-deg X] [--step-mm H]
//            [--block-seed N] [--block-height-mm H] [--no-render] [--help]
//
// Writes DIR/arms.xml (the model, loadable in MuJoCo's viewer), DIR/summary.json, DIR/log.csv,
// DIR/NAME.png (through plot_sim.py and Debian's matplotlib; skipped with a warning without it) and
// DIR/NAME_filmstrip.png (six offscreen frames; not with --no-render).
// Exit 0: the run completed (whatever `passed` says); 1: the model or the scenario could not be set up;
// 2: bad options.
#include <sys/stat.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "mujoco/experiment.hpp"
#include "mujoco/experiments.hpp"
#include "mujoco/render.hpp"

namespace {

using arms::mujoco::RunOptions;

constexpr const char* kUsage =
    "usage: arms_sim --experiment NAME --output-dir DIR [options]\n"
    "  --experiment NAME        stand, exp2, exp3, exp6, exp4, exp5 or exp7 (those built: see docs/simulation.md)\n"
    "  --output-dir DIR         where summary.json, log.csv, arms.xml and the figures go (created)\n"
    "  --duration S             cut the scenario short after S seconds (>= 0)\n"
    "  --mass-scale X           every link mass times X (0.1..10, default 1)\n"
    "  --payload-kg X           extra mass on the carried object, kg (0..10, default 0)\n"
    "  --friction MU            ground friction coefficient (0.05..5, default 0.8)\n"
    "  --trajectory-mode M      paper or no-overshoot (default)\n"
    "  --seed N                 perturbs joint friction and damping by up to +-20 % and the start pose by\n"
    "                           up to 2 mm (default 1; 0: no perturbation)\n"
    "  --slope-deg X            exp4: the incline, deg (0..15, default 10); exp7: the lawn's (0..10, default 8)\n"
    "  --step-mm H              exp7: the step's height, mm (40..80, default 80)\n"
    "  --block-seed N           exp5: the block layout, any integer 0..2^63-1 (default 1)\n"
    "  --block-height-mm H      exp5: the tallest block, mm (20..60, default 50)\n"
    "  --no-render              no filmstrip\n"
    "  --help                   this text\n";

bool parse_double(std::string_view text, double& out) {
  if (text.empty()) return false;
  if (text.front() == '+') text.remove_prefix(1);
  const char* end = text.data() + text.size();
  const auto r = std::from_chars(text.data(), end, out);
  return r.ec == std::errc() && r.ptr == end && std::isfinite(out);
}

int bad(const std::string& message) {
  std::fprintf(stderr, "arms_sim: %s\n%s", message.c_str(), kUsage);
  return 2;
}

// Parses argv into o; returns -1 to go on, else the exit code.
int parse(int argc, char** argv, RunOptions& o) {
  bool have_experiment = false, have_dir = false;
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    std::string value;
    bool has_value = false;
    if (const auto eq = arg.find('='); arg.rfind("--", 0) == 0 && eq != std::string::npos) {
      value = arg.substr(eq + 1);
      arg = arg.substr(0, eq);
      has_value = true;
    }
    const auto take = [&](const char* name) -> bool {
      if (has_value) return true;
      if (i + 1 >= argc) return false;
      value = argv[++i];
      (void)name;
      return true;
    };
    const auto number = [&](const char* name, double lo, double hi, double& out) -> int {
      if (!take(name)) return bad(std::string(name) + " needs a value");
      if (!parse_double(value, out)) return bad(std::string(name) + ": '" + value + "' is not a number");
      if (!(out >= lo && out <= hi)) {
        return bad(std::string(name) + ": " + value + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
      }
      return -1;
    };
    int r = -1;
    if (arg == "--help" || arg == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (arg == "--experiment") {
      if (!take("--experiment")) return bad("--experiment needs a value");
      bool known = false;
      for (const std::string_view n : arms::mujoco::kExperimentNames) known = known || n == value;
      if (!known) return bad("--experiment: unknown or not built: '" + value + "'");
      o.experiment = value;
      have_experiment = true;
    } else if (arg == "--output-dir") {
      if (!take("--output-dir") || value.empty()) return bad("--output-dir needs a directory");
      o.output_dir = value;
      have_dir = true;
    } else if (arg == "--duration") {
      r = number("--duration", 0.0, 1e6, o.duration);
    } else if (arg == "--mass-scale") {
      r = number("--mass-scale", 0.1, 10.0, o.mass_scale);
    } else if (arg == "--payload-kg") {
      r = number("--payload-kg", 0.0, 10.0, o.payload_kg);
    } else if (arg == "--friction") {
      r = number("--friction", 0.05, 5.0, o.friction);
    } else if (arg == "--trajectory-mode") {
      if (!take("--trajectory-mode")) return bad("--trajectory-mode needs a value");
      if (value == "paper") {
        o.paper_mode = true;
      } else if (value == "no-overshoot") {
        o.paper_mode = false;
      } else {
        return bad("--trajectory-mode: '" + value + "' is neither paper nor no-overshoot");
      }
    } else if (arg == "--seed") {
      if (!take("--seed")) return bad("--seed needs a value");
      std::uint64_t seed = 0;
      const char* end = value.data() + value.size();
      const auto res = std::from_chars(value.data(), end, seed);
      if (value.empty() || res.ec != std::errc() || res.ptr != end) return bad("--seed: '" + value + "' is not a non-negative integer");
      o.seed = seed;
    } else if (arg == "--slope-deg") {
      r = number("--slope-deg", 0.0, 15.0, o.slope_deg);
    } else if (arg == "--step-mm") {
      r = number("--step-mm", 40.0, 80.0, o.step_mm);
    } else if (arg == "--block-seed") {
      if (!take("--block-seed")) return bad("--block-seed needs a value");
      std::int64_t seed = -1;
      const char* end = value.data() + value.size();
      const auto res = std::from_chars(value.data(), end, seed);
      if (value.empty() || res.ec != std::errc() || res.ptr != end || seed < 0) {
        return bad("--block-seed: '" + value + "' is not an integer in [0, 2^63-1]");
      }
      o.block_seed = seed;
    } else if (arg == "--block-height-mm") {
      r = number("--block-height-mm", 20.0, 60.0, o.block_height_mm);
    } else if (arg == "--no-render") {
      if (has_value) return bad("--no-render takes no value");
      o.render = false;
    } else {
      return bad("unknown option '" + arg + "'");
    }
    if (r >= 0) return r;
  }
  if (!have_experiment) return bad("--experiment is required");
  if (!have_dir) return bad("--output-dir is required");
  if (!std::isnan(o.slope_deg) && o.experiment != "exp4" && o.experiment != "exp7") {
    return bad("--slope-deg applies to exp4 and exp7 only");
  }
  if (!std::isnan(o.slope_deg) && o.experiment == "exp7" && o.slope_deg > 10.0) return bad("--slope-deg: exp7's lawn is 0..10");
  if (!std::isnan(o.step_mm) && o.experiment != "exp7") return bad("--step-mm applies to exp7 only");
  if (o.block_seed >= 0 && o.experiment != "exp5") return bad("--block-seed applies to exp5 only");
  if (!std::isnan(o.block_height_mm) && o.experiment != "exp5") return bad("--block-height-mm applies to exp5 only");
  return -1;
}

std::string json_number(double x) {
  if (!std::isfinite(x)) return "null";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.9g", x);
  return buf;
}

bool write_summary(const std::string& path, const arms::mujoco::Summary& s) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) return false;
  const auto b = [](bool v) { return v ? "true" : "false"; };
  std::fprintf(f, "{\n");
  std::fprintf(f, "  \"experiment\": \"%s\",\n", s.experiment.c_str());
  std::fprintf(f, "  \"sim_time_s\": %s,\n", json_number(s.sim_time_s).c_str());
  std::fprintf(f, "  \"real_time_factor\": %s,\n", json_number(s.real_time_factor).c_str());
  std::fprintf(f, "  \"passed\": %s,\n", b(s.passed));
  std::fprintf(f, "  \"fell\": %s,\n", b(s.fell));
  std::fprintf(f, "  \"planned_distance_m\": %s,\n", json_number(s.planned_distance_m).c_str());
  std::fprintf(f, "  \"distance_m\": %s,\n", json_number(s.distance_m).c_str());
  std::fprintf(f, "  \"planned_heading_change_deg\": %s,\n", json_number(s.planned_heading_change_deg).c_str());
  std::fprintf(f, "  \"heading_change_deg\": %s,\n", json_number(s.heading_change_deg).c_str());
  std::fprintf(f, "  \"max_tilt_deg\": %s,\n", json_number(s.max_tilt_deg).c_str());
  std::fprintf(f, "  \"min_torso_height_m\": %s,\n", json_number(s.min_torso_height_m).c_str());
  std::fprintf(f, "  \"object_carried\": %s,\n", s.object_carried ? b(*s.object_carried) : "null");
  std::fprintf(f, "  \"object_min_height_m\": %s,\n",
               s.object_min_height_m ? json_number(*s.object_min_height_m).c_str() : "null");
  std::fprintf(f, "  \"rms_tracking_error_rad\": %s,\n", json_number(s.rms_tracking_error_rad).c_str());
  std::fprintf(f, "  \"max_tracking_error_rad\": %s,\n", json_number(s.max_tracking_error_rad).c_str());
  std::fprintf(f, "  \"torque_saturation_fraction\": %s,\n", json_number(s.torque_saturation_fraction).c_str());
  std::fprintf(f, "  \"reference_limit_violations\": %ld,\n", s.reference_limit_violations);
  std::fprintf(f, "  \"torque_limit_violations\": %ld,\n", s.torque_limit_violations);
  std::fprintf(f, "  \"fault_bits\": %u,\n", static_cast<unsigned>(s.fault_bits));
  std::fprintf(f, "  \"controller_ns_median\": %s,\n", json_number(s.controller_ns_median).c_str());
  std::fprintf(f, "  \"terrain\": \"%s\",\n", s.terrain.c_str());  // the experiments' text: no quotes or backslashes
  std::fprintf(f, "  \"progress_m\": %s\n", json_number(s.progress_m).c_str());
  std::fprintf(f, "}\n");
  return std::fclose(f) == 0;
}

bool make_dirs(const std::string& dir) {
  std::string partial;
  for (std::size_t i = 0; i <= dir.size(); ++i) {
    if (i == dir.size() || dir[i] == '/') {
      if (!partial.empty() && mkdir(partial.c_str(), 0777) != 0 && errno != EEXIST) return false;
    }
    if (i < dir.size()) partial += dir[i];
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  RunOptions o;
  if (const int r = parse(argc, argv, o); r >= 0) return r;
  if (!make_dirs(o.output_dir)) {
    std::fprintf(stderr, "arms_sim: cannot create %s: %s\n", o.output_dir.c_str(), std::strerror(errno));
    return 1;
  }
  arms::mujoco::Experiment e;
  std::string error;
  if (!arms::mujoco::build_experiment(o, e, error)) {
    std::fprintf(stderr, "arms_sim: %s\n", error.c_str());
    return 1;
  }
  if (o.seed != 0) {
    // Seeded perturbations (--help): joint friction and damping +-20 %.
    std::mt19937_64 rng(o.seed);
    std::uniform_real_distribution<double> u(0.8, 1.2);
    e.model.joint_friction *= u(rng);
    e.model.joint_damping *= u(rng);
    e.model.spring13_damping *= u(rng);
    e.model.knee_spring_damping *= u(rng);
    std::uniform_real_distribution<double> d(-0.002, 0.002);
    e.start_offset = Eigen::Vector3d(d(rng), d(rng), 0.0);
  }
  arms::mujoco::Runner runner(o, e);
  const std::string xml_path = o.output_dir + "/arms.xml";
  if (std::FILE* f = std::fopen(xml_path.c_str(), "w")) {
    const std::string xml = runner.mjcf();
    std::fwrite(xml.data(), 1, xml.size(), f);
    std::fclose(f);
  } else {
    std::fprintf(stderr, "arms_sim: cannot write %s\n", xml_path.c_str());
    return 1;
  }
  if (!runner.setup(error)) {
    std::fprintf(stderr, "arms_sim: %s\n", error.c_str());
    return 1;
  }
  const std::string log_path = o.output_dir + "/log.csv";
  std::FILE* log = std::fopen(log_path.c_str(), "w");
  if (log == nullptr) {
    std::fprintf(stderr, "arms_sim: cannot write %s\n", log_path.c_str());
    return 1;
  }
  arms::mujoco::Filmstrip film;
  const double planned = e.scenario.duration() + e.lead_in;
  const double length = o.duration >= 0.0 ? std::min(o.duration, planned) : planned;
  const bool render = o.render && film.init(runner.world(), error, e.camera_azimuth);
  if (o.render && !render) std::fprintf(stderr, "arms_sim: warning: no filmstrip (%s)\n", error.c_str());
  std::function<void(arms::mujoco::World&, double)> frame;
  if (render) frame = [&film](arms::mujoco::World& w, double t) { film.capture(w, t); };
  const arms::mujoco::Summary s = runner.run(log, 20, frame, length / 5.0 - 1e-6);
  std::fclose(log);
  if (s.setup_failed) {
    std::fprintf(stderr, "arms_sim: %s\n", s.why_failed.c_str());
    return 1;
  }
  if (!write_summary(o.output_dir + "/summary.json", s)) {
    std::fprintf(stderr, "arms_sim: cannot write summary.json\n");
    return 1;
  }
  if (render) {
    film.capture(runner.world(), s.sim_time_s);
    const std::string png = o.output_dir + "/" + o.experiment + "_filmstrip.png";
    if (!film.write(png, error)) std::fprintf(stderr, "arms_sim: warning: filmstrip: %s\n", error.c_str());
  }
  const std::string cmd = std::string("/usr/bin/python3 '") + ARMS_SIM_PLOT_SCRIPT + "' '" + o.output_dir + "' '" +
                          o.experiment + "' > /dev/null 2>&1";
  if (std::system(cmd.c_str()) != 0) {
    std::fprintf(stderr, "arms_sim: warning: no %s.png (plot_sim.py needs Debian's python3-matplotlib)\n",
                 o.experiment.c_str());
  }
  std::printf("%s: passed %s, sim %.2f s, real-time factor %.2f, distance %.3f m (plan %.3f), heading %.1f deg "
              "(plan %.1f), max tilt %.1f deg, controller %.0f ns%s%s\n",
              s.experiment.c_str(), s.passed ? "true" : "false", s.sim_time_s, s.real_time_factor, s.distance_m,
              s.planned_distance_m, s.heading_change_deg, s.planned_heading_change_deg, s.max_tilt_deg,
              s.controller_ns_median, s.passed ? "" : ": ", s.passed ? "" : s.why_failed.c_str());
  if (!s.saturations.empty()) {
    std::printf("first samples at |tau| = F:");
    for (std::size_t i = 0; i < s.saturations.size() && i < 8; ++i) {
      std::printf(" %s at %.4f s", arms::mujoco::kMotorJointNames[s.saturations[i].second], s.saturations[i].first);
    }
    std::printf("\n");
  }
  std::printf("max |tau|/F per motor:");
  for (double f : s.max_torque_fraction) std::printf(" %.2f", f);
  std::printf("\n");
  return 0;
}
