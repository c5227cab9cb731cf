// SPDX-License-Identifier: MIT
// Wiring check for the Interface boards: opens the D/A and counter boards with the
// ARMS default channels, keeps every output at 0 V with the amplifiers off (it never
// enables), and prints the 12 counter values and joint angles a few times per second.
// Turn each joint by hand and check the sign and scale before running a controller.
//   arms_interface_board_check [SECONDS]
#include <cstdio>
#include <string>
#include <time.h>

#include "drivers/interface_board.hpp"
#include "replay/csv.hpp"

int main(int argc, char** argv) {
  using namespace arms::drivers;
  double seconds = 10.0;
  // The tools' one number parser (replay/csv.hpp): the whole text, decimal, finite.
  if (argc > 2 || (argc == 2 && (csv::parse_number(argv[1], seconds) != csv::NumberError::kNone ||
                                 !(seconds > 0.0 && seconds <= 86400.0)))) {
    std::fprintf(stderr, "usage: arms_interface_board_check [SECONDS]   (0 < SECONDS <= 86400, default 10)\n");
    return 2;
  }
  InterfaceBoard<> board(arms_default_channels(), InterfaceConfig{});
  const BoardStatus s = board.open();
  if (s != BoardStatus::kOk) {
    std::fprintf(stderr, "open: %s (device code 0x%08X)\n", to_string(s), static_cast<unsigned>(board.last_error()));
    return 1;
  }
  const JointArray<double> zero{};
  JointReading<double> r;
  const std::int64_t end = board.now_ns() + static_cast<std::int64_t>(seconds * 1e9);
  while (board.now_ns() < end) {
    const BoardStatus rs = board.read(r);
    if (rs != BoardStatus::kOk) {
      std::fprintf(stderr, "read: %s (device code 0x%08X)\n", to_string(rs), static_cast<unsigned>(board.last_error()));
      return 1;
    }
    (void)board.write(zero);  // disabled: outputs the zero-torque words
    for (std::size_t i = 0; i < kMotorCount; ++i) {
      std::printf("%s %10u %+9.5f  ", std::string(arms::robot::kArmsJoints[i].name).c_str(),
                  static_cast<unsigned>(r.raw[i]), r.angle[i]);
      if (i % 4 == 3) std::printf("\n");
    }
    std::printf("\n");
    timespec ts{0, 200'000'000};
    nanosleep(&ts, nullptr);
  }
  return 0;
}
