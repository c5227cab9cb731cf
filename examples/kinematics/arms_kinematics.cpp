// SPDX-License-Identifier: MIT
//! @file
//! arms_kinematics: FK and closed-form IK of one ARMS arm over CSV, with the
//! ARMS default geometry (include/arms/robot/arms_geometry.hpp, assumed
//! numbers) and Table I's joint limits.
//!
//!   arms_kinematics fk --arm N < angles.csv  > targets.csv
//!   arms_kinematics ik --arm N < targets.csv > angles.csv
//!   arms_kinematics fk --arm 2 < q.csv | arms_kinematics ik --arm 2     (round trip)
//!
//! fk writes exactly the columns ik reads; ik writes the joint columns fk
//! reads (plus status and error, which fk ignores). Input columns are found
//! by name in the header, in any order; other columns are ignored.
//! Exit status 0, or 2 with "line L, field "name": ..." on stderr for bad input or options.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "arms/kinematics.hpp"
#include "arms/robot/arms_geometry.hpp"
#include "../replay/csv.hpp"

namespace {

namespace kin = arms::kinematics;

//! Something the user can fix: printed on stderr, exit status 2.
struct UserError {
  std::string message;
};

void print_help() {
  std::fputs(
      "usage: arms_kinematics fk|ik --arm N   (CSV on stdin, CSV on stdout)\n"
      "\n"
      "  fk  reads joint angles, writes the arm's IK target\n"
      "  ik  reads IK targets, writes joint angles, status and error\n"
      "  --arm N   1 (wheel arm), 2 (right leg arm), 3 (left leg arm), 4 (manipulation arm)\n"
      "  --help    print this help and exit\n"
      "\n"
      "Columns (found by name in the header line; other columns are ignored):\n"
      "  joint angles (fk input, ik output):  q1,q2,q3 (Arm 4: q1,q2), rad: theta_N1, theta_N2, theta_N3\n"
      "  targets (fk output, ik input), torso frame (x forward, y left, z up):\n"
      "    x,y,z      m: Arm 1 wheel centre, Arms 2/3 foot, Arm 4 end-effector point\n"
      "    heading    rad (Arm 1 only): wheel rolling direction in the torso x-y plane, from x towards y\n"
      "  ik also writes:\n"
      "    status     ok | unreachable (nearest reachable point returned) | joint_limit (clamped into\n"
      "               Table I's limits) | invalid_target\n"
      "    error      m: distance between the reached point and the target (Arm 1: the heading error in rad\n"
      "               is folded in only through status)\n"
      "ik starts from q = 0 (clamped into the limits) and then uses each row's answer as the current angles\n"
      "of the next row, so along a trajectory it stays on the closest branch.\n"
      "Numbers: decimal or exponent notation; nan/inf are accepted by the parser (ik reports invalid_target,\n"
      "fk propagates them). Malformed input: \"line L, field \\\"name\\\": ...\" on stderr, exit status 2.\n",
      stdout);
}

struct Columns {
  std::vector<std::string> names;  // of the header
  std::vector<int> wanted;         // index into the row per wanted name
};

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(csv::trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos
                                                                                   : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

Columns find_columns(std::string_view header, const std::vector<std::string>& wanted) {
  Columns c;
  for (std::string_view f : split(header)) c.names.emplace_back(f);
  for (const std::string& name : wanted) {
    int index = -1;
    for (std::size_t i = 0; i < c.names.size(); ++i) {
      if (c.names[i] == name) index = static_cast<int>(i);
    }
    if (index < 0) throw UserError{"line 1: the header has no column named \"" + name + "\""};
    c.wanted.push_back(index);
  }
  return c;
}

//! Reads the wanted numbers of one row; errors name the line and field.
void read_row(std::string_view line, long line_number, const Columns& c, double* out) {
  const std::vector<std::string_view> fields = split(line);
  if (fields.size() != c.names.size()) {
    throw UserError{"line " + std::to_string(line_number) + ": " + std::to_string(fields.size()) +
                    " fields, the header has " + std::to_string(c.names.size())};
  }
  for (std::size_t k = 0; k < c.wanted.size(); ++k) {
    const auto column = static_cast<std::size_t>(c.wanted[k]);
    if (!csv::parse_double(fields[column], out[k])) {
      throw UserError{"line " + std::to_string(line_number) + ", field \"" + c.names[column] + "\": \"" +
                      std::string(fields[column]) + "\" is not a number"};
    }
  }
}

std::vector<std::string> joint_names(int arm) {
  return arm == 4 ? std::vector<std::string>{"q1", "q2"} : std::vector<std::string>{"q1", "q2", "q3"};
}
std::vector<std::string> target_names(int arm) {
  return arm == 1 ? std::vector<std::string>{"x", "y", "z", "heading"} : std::vector<std::string>{"x", "y", "z"};
}

template <typename Arm>
Eigen::Vector3d start_angles(const Arm& arm) {
  const auto& p = arm.parameters();
  return Eigen::Vector3d(arms::kinematics::detail::clamp(0.0, p.angle_min[0], p.angle_max[0]),
                         arms::kinematics::detail::clamp(0.0, p.angle_min[1], p.angle_max[1]),
                         arms::kinematics::detail::clamp(0.0, p.angle_min[2], p.angle_max[2]));
}

void run(bool forward, int arm_number, std::FILE* in, std::FILE* out) {
  csv::LineReader reader(in);
  csv::Writer writer(out);
  std::string_view line;
  long line_number = 0;
  bool have_header = false;
  while (reader.next(line)) {
    ++line_number;
    if (!csv::trim(line).empty()) {
      have_header = true;
      break;
    }
  }
  const std::vector<std::string> inputs = forward ? joint_names(arm_number) : target_names(arm_number);
  if (!have_header) {
    throw UserError{"line 1: empty input, expected a header row with the columns " + [&] {
      std::string s;
      for (const auto& n : inputs) s += (s.empty() ? "" : ",") + n;
      return s;
    }()};
  }
  const Columns columns = find_columns(line, inputs);
  std::string header;
  for (const auto& n : forward ? target_names(arm_number) : joint_names(arm_number)) {
    header += (header.empty() ? "" : ",") + n;
  }
  if (!forward) header += ",status,error";
  writer.text(header + "\n");

  const kin::WheelArmd arm1(arms::robot::arms_arm1());
  const kin::LegArmd leg(arm_number == 3 ? arms::robot::arms_arm3() : arms::robot::arms_arm2());
  const kin::PanTiltArmd arm4(arms::robot::arms_arm4());
  Eigen::Vector3d current = arm_number == 1 ? start_angles(arm1) : start_angles(leg);
  Eigen::Vector2d current4(0.0, 0.0);
  double v[4] = {0, 0, 0, 0};
  const auto status_text = [&](kin::IkStatus s) {
    writer.text(",");
    writer.text(kin::to_string(s));
  };
  while (reader.next(line)) {
    ++line_number;
    if (csv::trim(line).empty()) continue;
    read_row(line, line_number, columns, v);
    if (forward) {
      if (arm_number == 1) {
        const kin::WheelTargetd t = arm1.fk(Eigen::Vector3d(v[0], v[1], v[2]));
        writer.field(t.position[0]);
        writer.field(t.position[1]);
        writer.field(t.position[2]);
        writer.field(t.heading);
      } else {
        const Eigen::Vector3d p = arm_number == 4 ? arm4.fk(Eigen::Vector2d(v[0], v[1]))
                                                  : leg.fk(Eigen::Vector3d(v[0], v[1], v[2]));
        writer.field(p[0]);
        writer.field(p[1]);
        writer.field(p[2]);
      }
    } else if (arm_number == 4) {
      const auto r = arm4.ik(Eigen::Vector3d(v[0], v[1], v[2]), current4);
      current4 = r.q;
      writer.field(r.q[0]);
      writer.field(r.q[1]);
      status_text(r.status);
      writer.field(r.error);
    } else {
      const auto r = arm_number == 1 ? arm1.ik(kin::WheelTargetd{Eigen::Vector3d(v[0], v[1], v[2]), v[3]}, current)
                                     : leg.ik(Eigen::Vector3d(v[0], v[1], v[2]), current);
      current = r.q;
      writer.field(r.q[0]);
      writer.field(r.q[1]);
      writer.field(r.q[2]);
      status_text(r.status);
      writer.field(r.error);
    }
    writer.end_row();
  }
  if (reader.failed()) throw UserError{"line " + std::to_string(line_number + 1) + ": read error"};
  if (!writer.flush()) throw UserError{"write error on stdout"};
}

}  // namespace

int main(int argc, char** argv) {
  try {
    bool forward = false, have_command = false;
    int arm = 0;
    for (int i = 1; i < argc; ++i) {
      const std::string_view a = argv[i];
      if (a == "--help" || a == "-h") {
        print_help();
        return 0;
      }
      if (a == "fk" || a == "ik") {
        if (have_command) throw UserError{"more than one command (fk, ik)"};
        have_command = true;
        forward = a == "fk";
      } else if (a == "--arm") {
        if (i + 1 >= argc) throw UserError{"--arm needs a value (1, 2, 3 or 4)"};
        const std::string_view value = argv[++i];
        if (value.size() != 1 || value[0] < '1' || value[0] > '4') {
          throw UserError{"--arm: \"" + std::string(value) + "\" is not 1, 2, 3 or 4"};
        }
        arm = value[0] - '0';
      } else {
        throw UserError{"unknown argument \"" + std::string(a) + "\" (see --help)"};
      }
    }
    if (!have_command) throw UserError{"missing command fk or ik (see --help)"};
    if (arm == 0) throw UserError{"missing --arm N (see --help)"};
    run(forward, arm, stdin, stdout);
    return 0;
  } catch (const UserError& error) {
    std::fflush(stdout);
    std::fprintf(stderr, "arms_kinematics: %s\n", error.message.c_str());
    return 2;
  }
}
