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
//! reads (plus status and error, which fk ignores). The round trip gives the
//! targets back; the joint angles only up to the branch (--branch asks for one). Input columns are found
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
      "  --branch B  ik only: closest (default) or the branch to take wherever it is inside the\n"
      "            limits (else the closest feasible one): Arm 1: 0 knee phi2 >= 0, 1 phi2 <= 0;\n"
      "            Arms 2/3: bit 0 knee phi3 <= 0, bit 1 foot above the pitch axis (0..3);\n"
      "            Arm 4: 0 pitch within +-pi/2, 1 flipped over\n"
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
      "fk | ik round-trips the targets, not always the joint angles: a target has several branches\n"
      "(e.g. the knee bent either way) and ik takes the closest to the previous row's answer, which\n"
      "may be the other one. Pass --branch B to ask for one.\n"
      "Input: a header line (a UTF-8 byte order mark is skipped), then at least one data row with exactly\n"
      "as many fields as the header. Numbers: decimal or exponent notation; nan/inf are accepted by the\n"
      "parser (ik reports invalid_target, fk propagates them); a number beyond the range of double is an\n"
      "error. Malformed input: \"line L, field \\\"name\\\": ...\" on stderr, exit status 2.\n",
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

Columns find_columns(std::string_view header, long line_number, const std::vector<std::string>& wanted) {
  if (header.substr(0, 3) == "\xEF\xBB\xBF") header.remove_prefix(3);  // a UTF-8 byte order mark
  Columns c;
  for (std::string_view f : split(header)) c.names.emplace_back(f);
  for (const std::string& name : wanted) {
    int index = -1;
    for (std::size_t i = 0; i < c.names.size(); ++i) {
      if (c.names[i] == name) index = static_cast<int>(i);
    }
    if (index < 0) {
      throw UserError{"line " + std::to_string(line_number) + ": the header has no column named \"" + name + "\""};
    }
    c.wanted.push_back(index);
  }
  return c;
}

//! Reads the wanted numbers of one row; errors name the line and field.
void read_row(std::string_view line, long line_number, const Columns& c, double* out) {
  const std::vector<std::string_view> fields = split(line);
  if (fields.size() < c.names.size()) {
    throw UserError{"line " + std::to_string(line_number) + ", field \"" + c.names[fields.size()] +
                    "\": missing (" + std::to_string(fields.size()) + " fields, the header has " +
                    std::to_string(c.names.size()) + ")"};
  }
  if (fields.size() > c.names.size()) {
    throw UserError{"line " + std::to_string(line_number) + ", field " + std::to_string(c.names.size() + 1) +
                    ": " + std::to_string(fields.size()) + " fields, the header has " +
                    std::to_string(c.names.size()) + " (a decimal comma? the decimal point is '.')"};
  }
  for (std::size_t k = 0; k < c.wanted.size(); ++k) {
    const auto column = static_cast<std::size_t>(c.wanted[k]);
    const csv::NumberError error = csv::parse_number(fields[column], out[k]);
    if (error != csv::NumberError::kNone) {
      throw UserError{"line " + std::to_string(line_number) + ", field \"" + c.names[column] + "\": " +
                      csv::printable(fields[column]) + " " + csv::to_string(error)};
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

void run(bool forward, int arm_number, std::uint8_t branch, std::FILE* in, std::FILE* out) {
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
  if (!have_header && reader.failed()) {
    throw UserError{"line " + std::to_string(line_number + 1) + ": read error: " + reader.error()};
  }
  if (!have_header) {
    throw UserError{"line 1: empty input, expected a header row with the columns " + [&] {
      std::string s;
      for (const auto& n : inputs) s += (s.empty() ? "" : ",") + n;
      return s;
    }()};
  }
  const Columns columns = find_columns(line, line_number, inputs);
  std::string header;
  for (const auto& n : forward ? target_names(arm_number) : joint_names(arm_number)) {
    header += (header.empty() ? "" : ",") + n;
  }
  if (!forward) header += ",status,error";
  bool header_written = false;  // with the first data row: header-only input is an error, nothing written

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
    if (!header_written) writer.text(header + "\n");
    header_written = true;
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
      const auto r = arm4.ik(Eigen::Vector3d(v[0], v[1], v[2]), current4, branch);
      current4 = r.q;
      writer.field(r.q[0]);
      writer.field(r.q[1]);
      status_text(r.status);
      writer.field(r.error);
    } else {
      const auto r = arm_number == 1
                         ? arm1.ik(kin::WheelTargetd{Eigen::Vector3d(v[0], v[1], v[2]), v[3]}, current, branch)
                         : leg.ik(Eigen::Vector3d(v[0], v[1], v[2]), current, branch);
      current = r.q;
      writer.field(r.q[0]);
      writer.field(r.q[1]);
      writer.field(r.q[2]);
      status_text(r.status);
      writer.field(r.error);
    }
    writer.end_row();
  }
  if (reader.failed()) {
    throw UserError{"line " + std::to_string(line_number + 1) + ": read error: " + reader.error()};
  }
  if (!header_written) {
    throw UserError{"line " + std::to_string(line_number) + ": no data rows after the header"};
  }
  if (!writer.flush()) throw UserError{"write error on stdout"};
}

}  // namespace

int main(int argc, char** argv) {
  try {
    bool forward = false, have_command = false;
    int arm = 0;
    std::string branch_text = "closest";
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
      } else if (a == "--branch") {
        if (i + 1 >= argc) throw UserError{"--branch needs a value (closest or a branch number, see --help)"};
        branch_text = argv[++i];
      } else {
        throw UserError{"unknown argument \"" + std::string(a) + "\" (see --help)"};
      }
    }
    if (!have_command) throw UserError{"missing command fk or ik (see --help)"};
    if (arm == 0) throw UserError{"missing --arm N (see --help)"};
    // Arms 1 and 4 have 2 branches, Arms 2 and 3 have 4.
    const int branches = arm == 2 || arm == 3 ? 4 : 2;
    std::uint8_t branch = kin::kClosestBranch;
    if (branch_text != "closest") {
      if (forward) throw UserError{"--branch is an option of ik (fk has one answer)"};
      if (branch_text.size() != 1 || branch_text[0] < '0' || branch_text[0] >= '0' + branches) {
        throw UserError{"--branch: " + csv::printable(branch_text) + " is not closest or 0.." +
                        std::to_string(branches - 1) + " (Arm " + std::to_string(arm) + ")"};
      }
      branch = static_cast<std::uint8_t>(branch_text[0] - '0');
    }
    run(forward, arm, branch, stdin, stdout);
    return 0;
  } catch (const UserError& error) {
    std::fflush(stdout);
    std::fprintf(stderr, "arms_kinematics: %s\n", error.message.c_str());
    return 2;
  }
}
