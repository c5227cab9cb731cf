// SPDX-License-Identifier: MIT
//! @file
//! The MuJoCo backend behind the drivers' Board contract (drivers/board.hpp),
//! the whole-robot counterpart of drivers/mock_board.hpp's 12 independent plants:
//!  * write_dac(): each D/A word becomes the voltage it produces
//!    (io::dac_code_to_volts: after the D/A's quantisation and clamping) and the
//!    joint torque the amplifier makes of it (io::volts_to_torque), 0 with the
//!    amplifiers off; the torques go to the model's motor actuators and the
//!    physics advances by one servo period Tc (`substeps` MuJoCo steps of Tc /
//!    substeps). So the simulation runs in step with the torque writes:
//!    deterministic, independent of the wall clock.
//!  * read_counters(): each MOTOR joint angle (not the link behind a spring)
//!    becomes the nearest count (io::angle_to_count) and the counter's raw value
//!    modulo 2^counter_bits (io::count_to_raw), decoded by the real MotorIo: the
//!    controller sees the quantised motor angles a real board gives it.
//!  * now_ns(): CLOCK_MONOTONIC (the watchdog needs wall time); sim_time_ns() is
//!    the simulated time.
//! The real-time calls are allocation-free and bounded (one mj_step per substep).
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "arms/io.hpp"
#include "drivers/board.hpp"
#include "mujoco/world.hpp"

namespace arms::mujoco {

//! The backend's parameters.
struct BackendConfig {
  World* world = nullptr;  ///< the loaded model; not owned, must outlive the backend
  int substeps = 1;        ///< MuJoCo steps per servo period (the model's timestep = Tc / substeps), 1..64
};

//! The MuJoCo backend (see the file comment and drivers/board.hpp's backend contract).
class MujocoBackend {
 public:
  MujocoBackend(const drivers::ChannelArray<double>& channels, const BackendConfig& config) noexcept
      : channels_(channels), config_(config) {}

  drivers::BoardStatus open() noexcept {
    if (config_.world == nullptr || !config_.world->loaded() || config_.substeps < 1 || config_.substeps > 64) {
      return drivers::BoardStatus::kConfigInvalid;
    }
    open_ = true;
    amplifiers_on_ = false;
    return drivers::BoardStatus::kOk;
  }
  void close() noexcept {
    open_ = false;
    amplifiers_on_ = false;
  }

  drivers::BoardStatus read_counters(drivers::RawCounts& raw) noexcept {
    if (!open_) return drivers::BoardStatus::kNotOpen;
    for (std::size_t i = 0; i < drivers::kMotorCount; ++i) {
      raw[i] = io::count_to_raw(channels_[i], io::angle_to_count(channels_[i], config_.world->motor_angle(i)));
    }
    return drivers::BoardStatus::kOk;
  }

  drivers::BoardStatus write_dac(const drivers::DacWords& words) noexcept {
    if (!open_) return drivers::BoardStatus::kNotOpen;
    for (std::size_t i = 0; i < drivers::kMotorCount; ++i) {
      torque_[i] = amplifiers_on_ ? io::volts_to_torque(channels_[i], io::dac_code_to_volts(channels_[i], words[i]))
                                  : 0.0;
      config_.world->set_torque(i, torque_[i]);
    }
    for (int s = 0; s < config_.substeps; ++s) config_.world->step();
    ++writes_;
    return drivers::BoardStatus::kOk;
  }

  drivers::BoardStatus set_amplifiers(bool on) noexcept {
    if (!open_) return drivers::BoardStatus::kNotOpen;
    amplifiers_on_ = on;
    return drivers::BoardStatus::kOk;
  }

  [[nodiscard]] std::int64_t now_ns() const noexcept { return drivers::monotonic_ns(); }
  [[nodiscard]] std::uint32_t last_error() const noexcept { return 0; }

  //! The joint torque applied during the last write, Nm (after the D/A; 0 with the amplifiers off).
  [[nodiscard]] double applied_torque(std::size_t motor) const noexcept { return torque_[motor]; }
  [[nodiscard]] std::int64_t writes() const noexcept { return writes_; }
  [[nodiscard]] double sim_time() const noexcept { return config_.world->time(); }  ///< s
  [[nodiscard]] World& world() noexcept { return *config_.world; }

 private:
  drivers::ChannelArray<double> channels_;
  BackendConfig config_;
  bool open_ = false;
  bool amplifiers_on_ = false;
  std::array<double, drivers::kMotorCount> torque_{};
  std::int64_t writes_ = 0;
};

//! The MuJoCo board: Board<MujocoBackend>. `MujocoBoard board(channels, BackendConfig{&world, 1});`
template <typename Scalar = double>
using MujocoBoard = drivers::Board<MujocoBackend, Scalar>;

}  // namespace arms::mujoco
