// SPDX-License-Identifier: MIT
//! @file
//! The per-arm kinematics of ARMS (the library's assumed geometry,
//! arms::robot::arms_arm1() ... arms_arm4()) over numpy arrays of rows:
//! fk, ik (with the branch and the status per row) and the Jacobians.
//!   Arm 1 (wheel): q (n, 3) -> target (n, 4) = wheel centre x, y, z (m), heading (rad)
//!   Arms 2, 3 (legs): q (n, 3) -> foot (n, 3), m
//!   Arm 4 (pan-tilt): q (n, 2) -> end-effector (n, 3), m
//! ik chains the rows like `arms_kinematics ik`: each row's answer is the next
//! row's `current` (the tie-breaker between branches), starting from `current`.
#include "arms/config.hpp"

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <optional>
#include <string>

#include "arms/kinematics/ik_status.hpp"
#include "arms/kinematics/leg_arm.hpp"
#include "arms/kinematics/pan_tilt_arm.hpp"
#include "arms/kinematics/wheel_arm.hpp"
#include "arms/kinematics/whole_body.hpp"
#include "arms/robot/arms_geometry.hpp"
#include "common.hpp"

namespace arms_python {
namespace {

namespace kin = arms::kinematics;

const kin::WheelArm<double>& arm1() {
  static const kin::WheelArm<double> arm(arms::robot::arms_arm1<double>());
  return arm;
}
const kin::LegArm<double>& leg(int number) {
  static const kin::LegArm<double> arm2(arms::robot::arms_arm2<double>());
  static const kin::LegArm<double> arm3(arms::robot::arms_arm3<double>());
  return number == 3 ? arm3 : arm2;
}
const kin::PanTiltArm<double>& arm4() {
  static const kin::PanTiltArm<double> arm(arms::robot::arms_arm4<double>());
  return arm;
}

void check_arm(int arm) {
  if (arm < 1 || arm > 4) throw py::value_error("arm must be 1, 2, 3 or 4");
}
int dof(int arm) { return arm == 4 ? 2 : 3; }
int target_width(int arm) { return arm == 1 ? 4 : 3; }

//! A (n, width) C-contiguous float64 view of `a`; a 1-D array of `width` is one row.
DoubleArray rows_of(const DoubleArray& a, int width, const char* name, bool& single) {
  single = a.ndim() == 1;
  const bool ok = (a.ndim() == 1 && a.shape(0) == width) || (a.ndim() == 2 && a.shape(1) == width);
  if (!ok) {
    throw py::value_error(std::string(name) + " must have shape (" + std::to_string(width) + ",) or (n, " +
                          std::to_string(width) + ")");
  }
  return a;
}

py::array_t<double> matrix(std::size_t n, int width, bool single) {
  if (single) return py::array_t<double>(static_cast<py::ssize_t>(width));
  return py::array_t<double>({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(width)});
}

py::array_t<double> fk(int arm, const DoubleArray& q_in) {
  check_arm(arm);
  bool single = false;
  const DoubleArray q = rows_of(q_in, dof(arm), "q", single);
  const std::size_t n = single ? 1 : static_cast<std::size_t>(q.shape(0));
  const int w = target_width(arm);
  py::array_t<double> out = matrix(n, w, single);
  const double* in = q.data();
  double* o = out.mutable_data();
  for (std::size_t k = 0; k < n; ++k) {
    const double* r = in + k * static_cast<std::size_t>(dof(arm));
    double* t = o + k * static_cast<std::size_t>(w);
    if (arm == 1) {
      const kin::WheelTarget<double> target = arm1().fk(Eigen::Vector3d(r[0], r[1], r[2]));
      t[0] = target.position.x();
      t[1] = target.position.y();
      t[2] = target.position.z();
      t[3] = target.heading;
    } else if (arm == 4) {
      const Eigen::Vector3d p = arm4().fk(Eigen::Vector2d(r[0], r[1]));
      t[0] = p.x();
      t[1] = p.y();
      t[2] = p.z();
    } else {
      const Eigen::Vector3d p = leg(arm).fk(Eigen::Vector3d(r[0], r[1], r[2]));
      t[0] = p.x();
      t[1] = p.y();
      t[2] = p.z();
    }
  }
  return out;
}

py::dict ik(int arm, const DoubleArray& target_in, std::optional<DoubleArray> current_in, int branch) {
  check_arm(arm);
  if (branch < -1 || branch > (arm == 2 || arm == 3 ? 3 : 1)) {
    throw py::value_error("branch must be -1 (the closest feasible) or one of the arm's branches");
  }
  const std::uint8_t preferred = branch < 0 ? kin::kClosestBranch : static_cast<std::uint8_t>(branch);
  bool single = false;
  const DoubleArray target = rows_of(target_in, target_width(arm), "target", single);
  const std::size_t n = single ? 1 : static_cast<std::size_t>(target.shape(0));
  const int d = dof(arm);
  double current[3] = {0.0, 0.0, 0.0};
  if (current_in) {
    if (current_in->ndim() != 1 || current_in->shape(0) != d) {
      throw py::value_error("current must have shape (" + std::to_string(d) + ",)");
    }
    for (int j = 0; j < d; ++j) current[j] = current_in->data()[j];
  }
  py::array_t<double> q = matrix(n, d, single);
  auto status = new_array<std::uint8_t>(n);
  auto branch_out = new_array<std::uint8_t>(n);
  auto feasible = new_array<std::uint8_t>(n);
  auto singular = new_array<bool>(n);
  auto error = new_array<double>(n);
  auto heading_error = new_array<double>(n);
  const double* t = target.data();
  const auto width = static_cast<std::size_t>(target_width(arm));
  for (std::size_t k = 0; k < n; ++k) {
    const double* r = t + k * width;
    kin::IkResult<double, 3> result3;
    kin::IkResult<double, 2> result2;
    if (arm == 1) {
      kin::WheelTarget<double> goal;
      goal.position = Eigen::Vector3d(r[0], r[1], r[2]);
      goal.heading = r[3];
      result3 = arm1().ik(goal, Eigen::Vector3d(current[0], current[1], current[2]), preferred);
    } else if (arm == 4) {
      result2 = arm4().ik(Eigen::Vector3d(r[0], r[1], r[2]), Eigen::Vector2d(current[0], current[1]), preferred);
    } else {
      result3 = leg(arm).ik(Eigen::Vector3d(r[0], r[1], r[2]), Eigen::Vector3d(current[0], current[1], current[2]),
                            preferred);
    }
    const auto store = [&](const auto& res) {
      for (int j = 0; j < d; ++j) {
        current[j] = res.q[j];
        q.mutable_data()[k * static_cast<std::size_t>(d) + static_cast<std::size_t>(j)] = res.q[j];
      }
      status.mutable_data()[k] = static_cast<std::uint8_t>(res.status);
      branch_out.mutable_data()[k] = res.branch;
      feasible.mutable_data()[k] = res.feasible_branches;
      singular.mutable_data()[k] = res.singular;
      error.mutable_data()[k] = res.error;
      heading_error.mutable_data()[k] = res.heading_error;
    };
    if (arm == 4) {
      store(result2);
    } else {
      store(result3);
    }
  }
  py::dict out;
  out["q"] = q;
  out["status"] = status;
  out["branch"] = branch_out;
  out["feasible_branches"] = feasible;
  out["singular"] = singular;
  out["error"] = error;
  out["heading_error"] = heading_error;
  return out;
}

py::array_t<double> jacobian(int arm, const DoubleArray& q) {
  check_arm(arm);
  const int d = dof(arm);
  if (q.ndim() != 1 || q.shape(0) != d) throw py::value_error("q must have shape (" + std::to_string(d) + ",)");
  const double* r = q.data();
  if (arm == 1) {
    const Eigen::Matrix<double, 4, 3> j = arm1().jacobian(Eigen::Vector3d(r[0], r[1], r[2]));
    return py::cast(Eigen::MatrixXd(j));
  }
  if (arm == 4) {
    const Eigen::Matrix<double, 6, 2> j = arm4().jacobian(Eigen::Vector2d(r[0], r[1]));
    return py::cast(Eigen::MatrixXd(j));
  }
  const Eigen::Matrix3d j = leg(arm).jacobian(Eigen::Vector3d(r[0], r[1], r[2]));
  return py::cast(Eigen::MatrixXd(j));
}


// ---------------------------------------------------------------------------
// Whole body (ARMS geometry, default settings). Layouts:
//   pose (6,): x, y, height (m), yaw, pitch, roll (rad), ground frame, R = R_z(yaw) R_y(pitch) R_x(roll)
//   contacts (10,): wheel contact x, y, z (m), wheel heading on the ground (rad), foot2 x, y, z, foot3 x, y, z (m)
//   q (11,): theta11 ... theta42, rad (the order of joints() without the wheel)

using WholeBody = kin::WholeBody<double>;

const WholeBody& whole_body() {
  static const WholeBody body(arms::robot::arms_whole_body<double>());
  return body;
}

const double* fixed(const DoubleArray& a, py::ssize_t n, const char* name) {
  if (a.ndim() != 1 || a.shape(0) != n) {
    throw py::value_error(std::string(name) + " must have shape (" + std::to_string(n) + ",)");
  }
  return a.data();
}

kin::TorsoPose<double> pose_from(const DoubleArray& a) {
  const double* v = fixed(a, 6, "pose");
  return {v[0], v[1], v[2], v[3], v[4], v[5]};
}

kin::GroundContacts<double> contacts_from(const DoubleArray& a) {
  const double* v = fixed(a, 10, "contacts");
  kin::GroundContacts<double> c;
  c.wheel = Eigen::Vector3d(v[0], v[1], v[2]);
  c.wheel_heading = v[3];
  c.foot2 = Eigen::Vector3d(v[4], v[5], v[6]);
  c.foot3 = Eigen::Vector3d(v[7], v[8], v[9]);
  return c;
}

WholeBody::Joints joints_from(const DoubleArray& a) {
  const double* v = fixed(a, kin::kArmJointCount, "q");
  WholeBody::Joints q;
  for (int j = 0; j < kin::kArmJointCount; ++j) q[j] = v[j];
  return q;
}

py::array_t<double> vector(const double* v, std::size_t n) {
  py::array_t<double> out(static_cast<py::ssize_t>(n));
  for (std::size_t i = 0; i < n; ++i) out.mutable_data()[i] = v[i];
  return out;
}

py::tuple end_effector(const DoubleArray& pose, const DoubleArray& q4) {
  const double* q = fixed(q4, 2, "q4");
  const WholeBody::EndEffector e = whole_body().end_effector(pose_from(pose), Eigen::Vector2d(q[0], q[1]));
  return py::make_tuple(vector(e.position.data(), 3), vector(e.pointing.data(), 3));
}

py::dict torso_ik(const DoubleArray& pose, const DoubleArray& contacts, const DoubleArray& current) {
  const WholeBody::Posture r = whole_body().torso_ik(pose_from(pose), contacts_from(contacts), joints_from(current));
  py::dict out;
  out["q"] = vector(r.q.data(), kin::kArmJointCount);
  py::array_t<std::uint8_t> arm_status(3);
  for (std::size_t i = 0; i < 3; ++i) arm_status.mutable_data()[i] = static_cast<std::uint8_t>(r.arm_status[i]);
  out["arm_status"] = arm_status;
  out["status"] = r.status;
  out["singular"] = r.singular;
  out["contact_error"] = r.contact_error;
  out["heading_error"] = r.heading_error;
  return out;
}

py::dict whole_body_solve(const DoubleArray& contacts, const DoubleArray& position, const DoubleArray& pointing,
                          const DoubleArray& start_pose, const DoubleArray& start_q) {
  kin::EndEffectorTarget<double> target;
  const double* p = fixed(position, 3, "position");
  const double* d = fixed(pointing, 3, "pointing");
  target.position = Eigen::Vector3d(p[0], p[1], p[2]);
  target.pointing = Eigen::Vector3d(d[0], d[1], d[2]);
  const kin::GroundContacts<double> c = contacts_from(contacts);
  const kin::TorsoPose<double> start = pose_from(start_pose);
  const WholeBody::Joints q0 = joints_from(start_q);
  WholeBody::Result r;
  {
    py::gil_scoped_release release;
    r = whole_body().solve(c, target, start, q0);
  }
  py::dict out;
  const double pose[6] = {r.pose.x, r.pose.y, r.pose.height, r.pose.yaw, r.pose.pitch, r.pose.roll};
  out["pose"] = vector(pose, 6);
  out["q"] = vector(r.q.data(), kin::kArmJointCount);
  out["status"] = static_cast<int>(r.status);
  out["status_text"] = kin::to_string(r.status);
  out["position_error"] = r.position_error;
  out["pointing_error"] = r.pointing_error;
  out["contact_error"] = r.contact_error;
  out["heading_error"] = r.heading_error;
  out["iterations"] = static_cast<int>(r.iterations);
  return out;
}

}  // namespace

void bind_kinematics(py::module_& m) {
  m.def("fk", &fk, py::arg("arm"), py::arg("q"),
        "Forward kinematics of ARMS arm 1-4 (torso frame). q: joint angles, rad, shape (dof,) or (n, dof) (dof 3, "
        "arm 4: 2). Returns arm 1: (wheel centre x, y, z in m, heading in rad); arms 2, 3: foot x, y, z (m); arm 4: "
        "end-effector x, y, z (m); one row per row of q.");
  m.def("ik", &ik, py::arg("arm"), py::arg("target"), py::arg("current") = py::none(), py::arg("branch") = -1,
        "Closed-form inverse kinematics of ARMS arm 1-4 over rows of targets (the layout fk returns). Each row's "
        "answer is the next row's `current` (rad, default zeros), the tie-breaker between branches. branch: -1 the "
        "feasible branch closest to current, else that branch where feasible. Returns a dict: q (rad, always inside "
        "the limits and finite), status (uint8: IkStatus values), branch, feasible_branches (bit b: branch b "
        "reaches the target), singular (bool), error (m), heading_error (arm 1, rad).");
  m.def("jacobian", &jacobian, py::arg("arm"), py::arg("q"),
        "The analytic Jacobian at q (rad): arm 1 (4, 3) (centre m/rad, heading rad/rad); arms 2, 3 (3, 3) m/rad; "
        "arm 4 (6, 2) (tip m/rad, then angular velocity rad/rad).");
  m.def("end_effector", &end_effector, py::arg("pose"), py::arg("q4"),
        "Arm 4's end-effector in the ground frame for the torso pose (6,: x, y, height m; yaw, pitch, roll rad; "
        "R = Rz(yaw) Ry(pitch) Rx(roll)) and theta41, theta42 (rad): (position (3,) m, unit pointing (3,)).");
  m.def("torso_ik", &torso_ik, py::arg("pose"), py::arg("contacts"), py::arg("current"),
        "Whole body, direct: the angles of Arms 1-3 (theta11..theta42, (11,), rad; Arm 4's copied from current) "
        "that keep the ground contacts (10,: wheel contact x, y, z m, wheel heading on the ground rad, foot2 "
        "x, y, z, foot3 x, y, z m) with the torso at pose (6,). Returns q, arm_status (3, IkStatus values), "
        "status, singular, contact_error (m), heading_error (rad).");
  m.def("whole_body_solve", &whole_body_solve, py::arg("contacts"), py::arg("position"), py::arg("pointing"),
        py::arg("start_pose"), py::arg("start_q"),
        "Whole body, inverse: a torso pose and all 11 angles that put Arm 4's end-effector at position (m) "
        "pointing along pointing while Arms 1-3 keep the contacts, from the warm start (start_pose, start_q). "
        "Returns pose (6,), q (11,), status (0 ok, 1 closest, 2 contacts_unreachable, 3 invalid_input), "
        "status_text, position_error (m), pointing_error (rad), contact_error (m), heading_error (rad), "
        "iterations. Releases the GIL.");
}

}  // namespace arms_python
