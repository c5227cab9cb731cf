// SPDX-License-Identifier: MIT
//! @file
//! arms_rt_runner: the ARMS controller of the paper's Fig. 3 on two periodic
//! threads against a board backend.
//!
//!  * servo thread, 4 kHz (Tc = 0.25 ms): read the 12 encoders, take the newest
//!    reference frame, PSMC of 12 motors (robot::RobotServo), write 12 torques,
//!    kick the watchdog;
//!  * trajectory thread, 2 kHz (T = 0.5 ms): sample the scenario (motion
//!    generator), IK of the four arms and the trajectory modification of 12
//!    motors (robot::RobotTrajectory), publish the frame;
//!  * between them a robot::LatestValue (wait-free triple buffer, no mutex);
//!  * a watchdog thread (1 kHz) that stops the board if the servo thread stops
//!    kicking for 2 ms (--watchdog-ms), and SIGINT/SIGTERM as the emergency stop.
//! mlockall, SCHED_FIFO (watchdog 90, servo 80, trajectory 70; the servo on the
//! last CPU, the others on CPU 0) and CPU affinity are applied when permitted,
//! with a warning otherwise; the CSV log is streamed through a wait-free ring by
//! the main thread at normal priority; deadlines are absolute
//! (clock_nanosleep, CLOCK_MONOTONIC, TIMER_ABSTIME). Run --help for the usage.
//!
//! The backends: `mock` (12 independent joint plants, drivers/mock_board.hpp) and, in builds with
//! MuJoCo, `mujoco` (the whole robot of arms_sim, mujoco/mujoco_backend.hpp: the physics advances Tc
//! per torque write, inside the servo thread's board I/O, paced by the wall clock). Both are a
//! Board<Backend>; the loops are one template instantiated per backend (run<Plant>), so the servo
//! thread's calls are direct, no virtual call.
#include <array>
#include <atomic>
#include <csignal>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <chrono>
#include <limits>
#include <thread>
#include <vector>

#include <unistd.h>

#include "arms/motion.hpp"
#include "arms/robot.hpp"
#include "drivers/board.hpp"
#include "drivers/mock_board.hpp"
#include "drivers/watchdog.hpp"
#include "periodic.hpp"
#include "../replay/csv.hpp"
#if ARMS_RT_RUNNER_WITH_MUJOCO
#include "mujoco_plant.hpp"
#endif

namespace {

using arms::robot::kJointCount;
using Angles = std::array<double, kJointCount>;

#if ARMS_RT_RUNNER_WITH_MUJOCO
constexpr bool kHaveMujoco = true;
#define ARMS_RT_RUNNER_MUJOCO_BUILT "this one is"
#else
constexpr bool kHaveMujoco = false;
#define ARMS_RT_RUNNER_MUJOCO_BUILT "this one is not"
#endif

constexpr const char* kUsage = R"(usage: arms_rt_runner [--duration SECONDS] [--scenario FILE] [--backend mock|mujoco]
                      [--log FILE] [--log-every N] [--watchdog-ms MS] [--help]

Runs the ARMS controller on two periodic threads against a board backend:
  servo thread       4 kHz: encoder read, PSMC of 12 motors, torque write
  trajectory thread  2 kHz: scenario sample, IK of 4 arms, trajectory modification of 12 motors
with a lock-free hand-off between them, a 2 ms watchdog on the servo thread and
SIGINT/SIGTERM as the emergency stop (zero torque, amplifiers off).

options:
  --duration SECONDS  how long to run, s (default 10; > 0, at most 3600)
  --scenario FILE     keyframe scenario CSV (format: docs/motion.md; columns
                      t,a1x,a1y,a1z,a1h,a2x,a2y,a2z,a3x,a3y,a3z,a4x,a4y,a4z,wheel_rate;
                      default: the built-in demo generator, arms_scenario demo)
  --backend mock      the board: mock (12 simulated joints, the default)
  --backend mujoco    the whole robot in MuJoCo (the arms_sim model; the physics
                      advances Tc = 0.25 ms per servo period, paced by the clock;
                      only in builds with MuJoCo, )" ARMS_RT_RUNNER_MUJOCO_BUILT R"()
  --log FILE          CSV log, written while running (default arms_rt_log.csv)
  --log-every N       log every N-th servo sample (default 4: 1 kHz; 1..1000000)
  --watchdog-ms MS    servo-thread watchdog timeout, ms (default 2 = 8 servo
                      periods; 0.5..1000). A virtual machine's scheduling
                      jitter can exceed 2 ms: the CI run uses 20.
  --help              this text

At exit it prints, per thread, the wake-up latency (min, median, p99, max, us)
and the overruns; then per motor and fault bit that was ever set (robot::fault
names, e.g. torque_saturated) the number of servo samples it was set in and
the first time (or "faults: none"); then the log's path; with --backend
mujoco then a line "robot: standing" or "robot: fell" (tilt over 20 deg, the
torso below half its start height or on the ground), its largest tilt, lowest
torso height and the simulated time. Fault bits and falls do not change
the exit status. The log has one row per logged servo sample: t (s since
start), seq (the reference frame used), board (board status), then per motor
M in theta11 theta12 theta13 theta21 theta22 theta23 theta31 theta32 theta33
theta41 theta42 theta_w: M_ref (held reference, rad), M (measured angle, rad),
M_tau (torque command, Nm), M_fault (robot::fault bits, decimal).

exit status: 0 the run completed; 1 the board tripped (watchdog, emergency
stop, I/O failure: the reason is printed), could not be opened, or the log
could not be written; 2 bad usage or bad input (the scenario's line and field
are printed; a --log file that cannot be created; --backend mujoco in a
build without MuJoCo).
)";

struct Options {
  double duration = 10.0;
  std::string scenario;  // empty: built-in demo
  std::string backend = "mock";
  std::string log = "arms_rt_log.csv";
  long log_every = 4;
  double watchdog_ms = 2.0;
};

[[noreturn]] void usage_error(const std::string& message) {
  std::cerr << "arms_rt_runner: " << message << "\n(run arms_rt_runner --help for the usage)\n";
  std::exit(2);
}

//! The tools' one number parser (csv::parse_number: the whole text, decimal, no spaces, no
//! hexadecimal), finite.
bool parse_number(const std::string& text, double& out) {
  double value = 0.0;
  if (csv::parse_number(text, value) != csv::NumberError::kNone || !std::isfinite(value)) return false;
  out = value;
  return true;
}

Options parse_options(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage_error(a + " needs a value");
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      std::exit(0);
    } else if (a == "--duration") {
      const std::string v = value();
      if (!parse_number(v, o.duration) || !(o.duration > 0) || o.duration > 3600) {
        usage_error("--duration: '" + v + "' is not a number of seconds in (0, 3600]");
      }
    } else if (a == "--scenario") {
      o.scenario = value();
    } else if (a == "--backend") {
      o.backend = value();
      if (o.backend == "mujoco" && !kHaveMujoco) {
        usage_error("--backend: 'mujoco' is not available in this build: it was configured without MuJoCo "
                    "(Debian libmujoco-dev; CMake option ARMS_WITH_MUJOCO)");
      }
      if (o.backend != "mock" && o.backend != "mujoco") {
        usage_error("--backend: '" + o.backend + "' is not available in this build (" +
                    (kHaveMujoco ? "mock, mujoco" : "mock") + ")");
      }
    } else if (a == "--log") {
      o.log = value();
    } else if (a == "--log-every") {
      const std::string v = value();
      double n = 0;
      if (!parse_number(v, n) || n < 1 || n != std::floor(n) || n > 1e6) {
        usage_error("--log-every: '" + v + "' is not an integer in [1, 1000000]");
      }
      o.log_every = static_cast<long>(n);
    } else if (a == "--watchdog-ms") {
      const std::string v = value();
      if (!parse_number(v, o.watchdog_ms) || o.watchdog_ms < 0.5 || o.watchdog_ms > 1000) {
        usage_error("--watchdog-ms: '" + v + "' is not a number of ms in [0.5, 1000]");
      }
    } else {
      usage_error("unknown option '" + a + "'");
    }
  }
  return o;
}

arms::motion::Scenario load_scenario(const Options& o) {
  arms::motion::Scenario scenario;
  if (o.scenario.empty()) {
    arms::motion::Generated demo = arms::motion::demo();
    if (!demo.ok()) {
      std::cerr << "arms_rt_runner: the built-in demo failed: " << demo.message << '\n';
      std::exit(1);
    }
    return demo.scenario;
  }
  // A directory opens as a stream but fails on the first read: refuse what is not a regular file.
  std::error_code error;
  if (std::filesystem::exists(o.scenario, error) && !std::filesystem::is_regular_file(o.scenario, error)) {
    usage_error("--scenario: cannot read '" + o.scenario + "': not a regular file");
  }
  std::ifstream in(o.scenario);
  if (!in) usage_error("--scenario: cannot open '" + o.scenario + "'");
  const arms::motion::ParseResult r = arms::motion::parse_scenario(in, scenario);
  if (!r.ok()) usage_error(o.scenario + ": " + r.message());
  return scenario;
}

// One log row: 12 motors x (reference, angle, torque, faults) and the frame, board status.
struct LogRow {
  double t = 0;
  std::uint64_t sequence = 0;
  arms::drivers::BoardStatus board = arms::drivers::BoardStatus::kOk;
  Angles reference{}, angle{}, torque{};
  std::array<arms::robot::FaultMask, kJointCount> faults{};
};

// The CSV log, streamed: the servo thread pushes rows into a fixed ring (wait-free, single
// producer, single consumer; a full ring drops the row and counts it), a writer thread at normal
// priority drains it into the file every 10 ms. Memory is bounded whatever --duration is.
class LogRing {
 public:
  explicit LogRing(std::size_t capacity) : rows_(capacity) {}
  bool push(const LogRow& row) noexcept {  // servo thread
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) == rows_.size()) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    rows_[head % rows_.size()] = row;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }
  template <typename Sink>
  std::size_t drain(Sink&& sink) {  // writer thread
    const std::size_t head = head_.load(std::memory_order_acquire);
    std::size_t tail = tail_.load(std::memory_order_relaxed);
    const std::size_t n = head - tail;
    for (; tail != head; ++tail) sink(rows_[tail % rows_.size()]);
    tail_.store(tail, std::memory_order_release);
    return n;
  }
  [[nodiscard]] std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }

 private:
  std::vector<LogRow> rows_;
  std::atomic<std::size_t> head_{0}, tail_{0};
  std::atomic<std::uint64_t> dropped_{0};
};

void write_log_header(std::ostream& out) {
  out << "t,seq,board";
  for (const auto& spec : arms::robot::kArmsJoints) {
    const std::string n(spec.name);
    out << ',' << n << "_ref," << n << ',' << n << "_tau," << n << "_fault";
  }
  out << '\n';
}

void write_log_row(std::ostream& out, const LogRow& r) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.6f,%llu,%d", r.t, static_cast<unsigned long long>(r.sequence),
                static_cast<int>(r.board));
  out << buf;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    std::snprintf(buf, sizeof buf, ",%.9g,%.9g,%.6g,%lu", r.reference[j], r.angle[j], r.torque[j],
                  static_cast<unsigned long>(r.faults[j]));
    out << buf;
  }
  out << '\n';
}

void print_stats(const char* name, double rate_hz, const arms_rt::PeriodStats& s) {
  std::printf("%-10s %7.0f %8zu %8llu %8llu", name, rate_hz, s.latency_ns.size(),
              static_cast<unsigned long long>(s.overruns), static_cast<unsigned long long>(s.skipped));
  if (s.latency_ns.empty()) {
    std::printf(" %10s %10s %10s %10s\n", "n/a", "n/a", "n/a", "n/a");
    return;
  }
  const auto us = [](std::int64_t ns) { return static_cast<double>(ns) / 1000.0; };
  std::printf(" %10.1f %10.1f %10.1f %10.1f\n", us(s.quantile(0.0)), us(s.quantile(0.5)), us(s.quantile(0.99)),
              us(s.quantile(1.0)));
}

//! The name of fault bit `bit` (robot::fault), "bit_N" for one without a name. The only place that
//! knows how the names are looked up.
std::string fault_name(std::size_t bit) {
  const int b = static_cast<int>(bit);
  return b < arms::robot::fault::kCount ? std::string(arms::robot::fault::name(b)) : "bit_" + std::to_string(bit);
}

//! Per motor and fault bit: in how many servo samples it was set, and the first one (filled by
//! the servo thread, read after it has joined; fixed size, no allocation).
struct FaultSummary {
  static constexpr std::size_t kBits = 8 * sizeof(arms::robot::FaultMask);
  std::array<std::array<std::uint64_t, kBits>, kJointCount> count{};
  std::array<std::array<std::uint64_t, kBits>, kJointCount> first{};  // servo sample index

  void add(std::uint64_t sample, const std::array<arms::robot::FaultMask, kJointCount>& faults) noexcept {
    for (std::size_t j = 0; j < kJointCount; ++j) {
      for (arms::robot::FaultMask m = faults[j]; m != 0; m &= m - 1) {  // each set bit
        std::size_t bit = 0;
        while (((m >> bit) & 1u) == 0) ++bit;
        if (count[j][bit]++ == 0) first[j][bit] = sample;
      }
    }
  }

  //! One line per motor and bit that was set: "theta32  torque_saturated  123 samples (0.5 %), first at 1.2345 s".
  void print(double tc, std::uint64_t samples) const {
    std::size_t lines = 0;
    for (std::size_t j = 0; j < kJointCount; ++j) {
      for (std::size_t bit = 0; bit < kBits; ++bit) {
        if (count[j][bit] == 0) continue;
        if (lines++ == 0) std::printf("faults (servo samples with the bit set, of %llu; robot::fault):\n",
                                      static_cast<unsigned long long>(samples));
        const std::string name(arms::robot::kArmsJoints[j].name);
        std::printf("  %-8s %-21s %9llu (%5.1f %%), first at %.4f s\n", name.c_str(), fault_name(bit).c_str(),
                    static_cast<unsigned long long>(count[j][bit]),
                    samples == 0 ? 0.0 : 100.0 * static_cast<double>(count[j][bit]) / static_cast<double>(samples),
                    static_cast<double>(first[j][bit]) * tc);
      }
    }
    if (lines == 0) std::printf("faults: none\n");
  }
};

std::atomic<bool> g_stop{false};

//! The mock backend: 12 independent joint plants starting in `start` at rest. What run() needs of
//! a plant: its Board, the posture the counters are homed to, the scenario command as the
//! controller gets it, the robot's parameters, a per-servo-sample observation (after the torque
//! write, servo thread) and its summary line; all of them no-ops here.
class MockPlant {
 public:
  using Board = arms::drivers::MockBoard<double>;

  MockPlant(double tc, const Angles& start)
      : board_(arms::drivers::arms_default_channels<double>(), config(tc, start)), start_(start) {}

  [[nodiscard]] const char* setup_error() const noexcept { return nullptr; }
  [[nodiscard]] Board& board() noexcept { return board_; }
  [[nodiscard]] const Angles& home() const noexcept { return start_; }
  [[nodiscard]] static arms::robot::RobotParameters<double> parameters() { return arms::robot::arms_robot<double>(); }
  [[nodiscard]] static const arms::robot::RobotCommand<double>& command(const arms::robot::RobotCommand<double>& c) noexcept {
    return c;
  }
  void observe() noexcept {}
  void print() const {}

 private:
  static arms::drivers::MockConfig config(double tc, const Angles& start) {
    arms::drivers::MockConfig mock;
    mock.period_s = tc;
    mock.start_angle = start;
    return mock;
  }
  Board board_;
  Angles start_;
};

//! The run on one backend: the board set up, the three threads, the statistics. Returns the exit
//! status. Instantiated per plant: the servo loop calls the board and the plant directly.
template <typename Plant>
int run(const Options& options, arms::motion::Sampler<double>& sampler, Plant& plant) {
  const arms::robot::RobotParameters<double> params = plant.parameters();
  const double T = params.trajectory_period();
  const double Tc = params.controller_period();
  const auto period_ns = static_cast<std::int64_t>(std::llround(T * 1e9));
  const auto servo_ns = static_cast<std::int64_t>(std::llround(Tc * 1e9));

  if (const char* e = plant.setup_error(); e != nullptr) {
    std::cerr << "arms_rt_runner: opening the " << options.backend << " board failed: " << e << '\n';
    return 1;
  }
  typename Plant::Board& board = plant.board();
  if (const auto s = board.open(); s != arms::drivers::BoardStatus::kOk) {
    std::cerr << "arms_rt_runner: opening the " << options.backend << " board failed: " << to_string(s) << '\n';
    return 1;
  }
  // Home the counters: this posture is `plant.home()`. (The simulated counters already encode
  // its angles; on the robot, this is where the homing procedure's known posture goes.)
  arms::drivers::JointReading<double> reading;
  if (const auto s = board.read(reading); s != arms::drivers::BoardStatus::kOk) {
    std::cerr << "arms_rt_runner: first encoder read failed: " << to_string(s) << '\n';
    return 1;
  }
  for (std::size_t j = 0; j < kJointCount; ++j) board.motor_io().home(j, reading.raw[j], plant.home()[j]);
  if (board.read(reading) != arms::drivers::BoardStatus::kOk) return 1;

  arms::robot::RobotTrajectory<double> trajectory(params, reading.angle);
  arms::robot::RobotServo<double> servo(params, reading.angle);
  if (!trajectory.config().ok()) {
    std::cerr << "arms_rt_runner: invalid robot parameters: " << to_string(trajectory.config().error) << '\n';
    return 2;
  }
  arms::robot::LatestValue<arms::robot::ReferenceFrame<double>> channel(trajectory.frame());
  const arms::robot::ReferenceFrame<double> first_frame = trajectory.frame();  // copied before the threads start

  std::ofstream log_file(options.log);
  if (!log_file) {
    std::cerr << "arms_rt_runner: --log: cannot write '" << options.log << "'\n";
    return 2;
  }
  write_log_header(log_file);
  LogRing ring(std::size_t{1} << 14);  // 1 << 14 rows (5.5 MB): 16 s of log at 1 kHz between two drains

  const auto servo_periods = static_cast<std::uint64_t>(std::llround(options.duration / Tc));
  const auto trajectory_periods = static_cast<std::uint64_t>(std::llround(options.duration / T));
  arms_rt::PeriodStats servo_stats, trajectory_stats;
  servo_stats.latency_ns.reserve(servo_periods);  // before the loops: no allocation in them
  trajectory_stats.latency_ns.reserve(trajectory_periods);

  std::vector<std::string> warnings;
  if (std::string w = arms_rt::lock_memory(); !w.empty()) warnings.push_back(w);
  const int cpus = static_cast<int>(std::thread::hardware_concurrency());
  const int servo_cpu = cpus > 1 ? cpus - 1 : -1;
  const int other_cpu = cpus > 1 ? 0 : -1;

  arms::drivers::Watchdog<typename Plant::Board> watchdog(
      board, static_cast<std::int64_t>(std::llround(options.watchdog_ms * 1e6)));
  arms::drivers::EmergencyStop::arm(board.latch());
  struct Disarm {
    ~Disarm() { arms::drivers::EmergencyStop::disarm(); }
  } disarm_at_exit;  // before `board` goes, whatever the return path
  std::signal(SIGINT, arms::drivers::EmergencyStop::handle_signal);
  std::signal(SIGTERM, arms::drivers::EmergencyStop::handle_signal);
  watchdog.kick();  // armed from here: a servo thread that never runs trips it
  if (board.enable() != arms::drivers::BoardStatus::kOk) {
    std::cerr << "arms_rt_runner: enabling the amplifiers failed: " << to_string(board.trip_reason()) << '\n';
    return 1;
  }

  // Start-up: each thread makes itself real-time, then waits for t0, which is set once all three
  // are ready, so the statistics do not include thread creation.
  std::atomic<int> ready{0};
  std::atomic<std::int64_t> start_ns{0};
  const auto wait_for_start = [&]() {
    ready.fetch_add(1, std::memory_order_acq_rel);
    std::int64_t t;
    // Sleep, not yield: a SCHED_FIFO thread that yields never lets the (normal-priority) main
    // thread run on a busy machine, and the start would never be given.
    while ((t = start_ns.load(std::memory_order_acquire)) == 0) std::this_thread::sleep_for(std::chrono::microseconds(200));
    return t;
  };
  std::string servo_warning, trajectory_warning, watchdog_warning;
  std::atomic<bool> servo_done{false};  // the servo thread has written its last torque
  FaultSummary fault_summary;            // written by the servo thread only
  std::uint64_t servo_samples = 0;       // likewise

  // The watchdog: SCHED_FIFO above the servo, polling every 1 ms on absolute deadlines.
  std::thread watchdog_thread([&] {
    watchdog_warning = arms_rt::make_realtime("watchdog thread", 90, other_cpu);
    const std::int64_t t0 = wait_for_start();
    for (std::int64_t k = 0; !servo_done.load(std::memory_order_acquire); ++k) {
      const timespec ts = arms_rt::to_timespec(t0 + k * 1'000'000);
      while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
      }
      if (watchdog.poll(arms_rt::now_ns()) != arms::drivers::TripReason::kNone) {
        g_stop.store(true, std::memory_order_release);
      }
    }
  });
  // The servo's deadlines are t0 + k Tc; the trajectory's half a servo period earlier, so that
  // frame k is published before the servo's samples 2k and 2k + 1 that use it (a frame that is
  // late shows as kReferenceStale, and the servo's ramp keeps the reference continuous).
  std::thread trajectory_thread([&] {
    trajectory_warning = arms_rt::make_realtime("trajectory thread", 70, other_cpu);
    const std::int64_t t0 = wait_for_start() - servo_ns / 2;
    arms_rt::run_periodic(t0, period_ns, trajectory_periods, g_stop, trajectory_stats, [&](std::uint64_t k) {
      const double t = sampler.start_time() + static_cast<double>(k + 1) * T;
      channel.publish(trajectory.step(plant.command(sampler.sample(t).command)));
      return true;
    });
  });
  std::thread servo_thread([&] {
    servo_warning = arms_rt::make_realtime("servo thread", 80, servo_cpu);
    arms::robot::ReferenceFrame<double> frame = first_frame;
    arms::robot::ServoOutput<double> out;
    arms::drivers::JointReading<double> r;
    Angles angle{};
    const std::int64_t t0 = wait_for_start();
    arms_rt::run_periodic(t0, servo_ns, servo_periods, g_stop, servo_stats, [&](std::uint64_t k) {
      const arms::drivers::BoardStatus read = board.read(r);
      // A failed read, or a counter value the unwrapper refused, is no angle: NaN, so that the
      // servo's encoder reactions (hold, then zero torque) apply.
      for (std::size_t j = 0; j < kJointCount; ++j) {
        const bool usable = read == arms::drivers::BoardStatus::kOk && r.encoder[j] != arms::io::EncoderStatus::kRawOutOfRange;
        angle[j] = usable ? r.angle[j] : std::numeric_limits<double>::quiet_NaN();
      }
      if (channel.read(frame)) (void)servo.set_reference(frame);
      servo.control(angle, out);
      const arms::drivers::BoardStatus written = board.write(out.tau);
      watchdog.kick();
      plant.observe();
      fault_summary.add(k, out.faults);
      servo_samples = k + 1;
      if (k % static_cast<std::uint64_t>(options.log_every) == 0) {
        LogRow row;
        row.t = static_cast<double>(k) * Tc;
        row.sequence = frame.sequence;
        row.board = read != arms::drivers::BoardStatus::kOk ? read : written;
        row.reference = out.reference;
        row.angle = r.angle;
        row.torque = out.tau;
        row.faults = out.faults;
        (void)ring.push(row);  // wait-free; a full ring drops the row (counted)
      }
      return !board.tripped();
    });
    g_stop.store(true, std::memory_order_release);
    servo_done.store(true, std::memory_order_release);  // no more kicks: the watchdog stops watching
  });
  // The log writer: this (main) thread, at normal priority.
  while (ready.load(std::memory_order_acquire) < 3) std::this_thread::sleep_for(std::chrono::microseconds(200));
  start_ns.store(arms_rt::now_ns() + 2 * period_ns, std::memory_order_release);
  std::size_t rows = 0;
  while (!g_stop.load(std::memory_order_acquire)) {
    rows += ring.drain([&](const LogRow& row) { write_log_row(log_file, row); });
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  trajectory_thread.join();
  servo_thread.join();
  watchdog_thread.join();
  rows += ring.drain([&](const LogRow& row) { write_log_row(log_file, row); });
  const bool tripped = board.tripped();
  const arms::drivers::TripReason reason = board.trip_reason();
  (void)board.disable();
  board.close();

  for (const std::string* w : {&servo_warning, &trajectory_warning, &watchdog_warning}) {
    if (!w->empty()) warnings.push_back(*w);
  }
  for (const std::string& w : warnings) std::cerr << "arms_rt_runner: warning: " << w << '\n';

  std::printf("arms_rt_runner: backend %s, scenario %s, %.3f s\n", options.backend.c_str(),
              options.scenario.empty() ? "built-in demo" : options.scenario.c_str(), options.duration);
  std::printf("%-10s %7s %8s %8s %8s %10s %10s %10s %10s\n", "thread", "rate_hz", "periods", "overruns", "skipped",
              "min_us", "median_us", "p99_us", "max_us");
  print_stats("servo", 1.0 / Tc, servo_stats);
  print_stats("trajectory", 1.0 / T, trajectory_stats);
  fault_summary.print(Tc, servo_samples);
  log_file.flush();
  if (!log_file) {
    std::cerr << "arms_rt_runner: writing the log '" << options.log << "' failed\n";
    return 1;
  }
  std::printf("log: %s (%zu rows", options.log.c_str(), rows);
  if (ring.dropped() != 0) std::printf(", %llu dropped: the writer fell behind", static_cast<unsigned long long>(ring.dropped()));
  std::printf(")\n");
  plant.print();
  if (tripped) {
    std::printf("stopped: %s\n", to_string(reason));
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Options options = parse_options(argc, argv);
  const arms::motion::Scenario scenario = load_scenario(options);
  arms::motion::Sampler<double> sampler(scenario);
#if ARMS_RT_RUNNER_WITH_MUJOCO
  if (options.backend == "mujoco") {
    arms_rt::MujocoPlant plant(scenario);
    return run(options, sampler, plant);
  }
#endif

  // The mock robot starts in the scenario's first posture (the IK of its first sample), at rest.
  const arms::robot::RobotParameters<double> params = MockPlant::parameters();
  Angles start{};
  {
    // The IK starts from the motion generator's nominal joints (its branch choice).
    const auto nominal = arms::motion::nominal_joints();
    for (std::size_t j = 0; j < arms::kinematics::kArmJointCount; ++j) start[j] = nominal[static_cast<Eigen::Index>(j)];
    arms::robot::RobotTrajectory<double> probe(params, start);
    (void)probe.step(sampler.sample_const(sampler.start_time()).command);
    start = probe.joint_command();
  }
  MockPlant plant(params.controller_period(), start);
  return run(options, sampler, plant);
}
