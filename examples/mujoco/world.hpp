// SPDX-License-Identifier: MIT
//! @file
//! A loaded MuJoCo model of ARMS and its state (mjModel + mjData), with the
//! addresses of the motor joints, springs, sites and bodies the simulation
//! reads. Configuration code (load) allocates; the per-step accessors do not.
//! Written against the MuJoCo 2.2 C API (mjVERSION_HEADER guards where 3.x differs).
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <cstddef>
#include <cstring>
#include <memory>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "arms/kinematics.hpp"
#include "arms/robot.hpp"
#include "mujoco/arms_model.hpp"

namespace arms::mujoco {

//! One MuJoCo model and data of the robot (not copyable).
class World {
 public:
  World() = default;
  World(const World&) = delete;
  World& operator=(const World&) = delete;
  ~World() { reset(); }

  //! Compiles `xml` (an MJCF document). false and `error` set when MuJoCo rejects it or a
  //! motor joint, site or body the simulation needs is missing.
  bool load(const std::string& xml, std::string& error) {
    reset();
    char message[1000] = "";
#if mjVERSION_HEADER >= 300
    // 3.x: mj_loadXML reads files only; buffers go through the VFS as well, with another API.
    auto vfs = std::make_unique<mjVFS>();
    mj_defaultVFS(vfs.get());
    if (mj_addBufferVFS(vfs.get(), "arms.xml", xml.data(), static_cast<int>(xml.size())) != 0) {
      error = "cannot put the model into MuJoCo's virtual file system";
      return false;
    }
    model_ = mj_loadXML("arms.xml", vfs.get(), message, sizeof(message));
    mj_deleteVFS(vfs.get());
#else
    auto vfs = std::make_unique<mjVFS>();  // large (mjMAXVFS entries): on the heap
    mj_defaultVFS(vfs.get());
    if (mj_makeEmptyFileVFS(vfs.get(), "arms.xml", static_cast<int>(xml.size())) != 0) {
      error = "cannot put the model into MuJoCo's virtual file system";
      return false;
    }
    const int index = mj_findFileVFS(vfs.get(), "arms.xml");
    std::memcpy(vfs->filedata[index], xml.data(), xml.size());
    model_ = mj_loadXML("arms.xml", vfs.get(), message, sizeof(message));
    mj_deleteVFS(vfs.get());
#endif
    if (model_ == nullptr) {
      error = std::string("MuJoCo rejected the model: ") + message;
      return false;
    }
    data_ = mj_makeData(model_);
    for (std::size_t j = 0; j < robot::kJointCount; ++j) {
      const int id = mj_name2id(model_, mjOBJ_JOINT, kMotorJointNames[j]);
      const int act = mj_name2id(model_, mjOBJ_ACTUATOR, kMotorJointNames[j]);
      if (id < 0 || act < 0) {
        error = std::string("the model has no motor joint or actuator ") + kMotorJointNames[j];
        return false;
      }
      qpos_[j] = model_->jnt_qposadr[id];
      dof_[j] = model_->jnt_dofadr[id];
      actuator_[j] = act;
    }
    const char* springs[3] = {"spring13", "spring23", "spring33"};
    for (std::size_t s = 0; s < 3; ++s) {
      const int id = mj_name2id(model_, mjOBJ_JOINT, springs[s]);
      if (id < 0) {
        error = std::string("the model has no joint ") + springs[s];
        return false;
      }
      spring_qpos_[s] = model_->jnt_qposadr[id];
    }
    torso_body_ = mj_name2id(model_, mjOBJ_BODY, "torso");
    torso_geom_ = mj_name2id(model_, mjOBJ_GEOM, "torso");
    floor_geom_ = mj_name2id(model_, mjOBJ_GEOM, "floor");
    const char* sites[4] = {"wheel_centre", "foot2", "foot3", "ee4"};
    for (std::size_t s = 0; s < 4; ++s) {
      site_[s] = mj_name2id(model_, mjOBJ_SITE, sites[s]);
      if (site_[s] < 0) {
        error = std::string("the model has no site ") + sites[s];
        return false;
      }
    }
    if (torso_body_ < 0 || torso_geom_ < 0 || floor_geom_ < 0) {
      error = "the model has no torso body/geom or floor";
      return false;
    }
    const int free_joint = model_->body_jntadr[torso_body_];
    torso_qpos_ = model_->jnt_qposadr[free_joint];
    return true;
  }

  [[nodiscard]] bool loaded() const noexcept { return model_ != nullptr && data_ != nullptr; }
  [[nodiscard]] mjModel* model() noexcept { return model_; }
  [[nodiscard]] mjData* data() noexcept { return data_; }
  [[nodiscard]] const mjModel* model() const noexcept { return model_; }
  [[nodiscard]] const mjData* data() const noexcept { return data_; }

  //! Motor j's joint angle (qpos), rad.
  [[nodiscard]] double motor_angle(std::size_t j) const noexcept { return data_->qpos[qpos_[j]]; }
  [[nodiscard]] double motor_velocity(std::size_t j) const noexcept { return data_->qvel[dof_[j]]; }
  void set_motor_angle(std::size_t j, double q) noexcept { data_->qpos[qpos_[j]] = q; }
  //! Deflection of spring s (0: Arm 1 steering, 1: Arm 2 knee, 2: Arm 3 knee), rad.
  [[nodiscard]] double spring(std::size_t s) const noexcept { return data_->qpos[spring_qpos_[s]]; }
  void set_torque(std::size_t j, double tau) noexcept { data_->ctrl[actuator_[j]] = tau; }

  //! Torso position (ground frame, m) and orientation.
  [[nodiscard]] Eigen::Vector3d torso_position() const noexcept {
    return {data_->qpos[torso_qpos_], data_->qpos[torso_qpos_ + 1], data_->qpos[torso_qpos_ + 2]};
  }
  [[nodiscard]] Eigen::Quaterniond torso_orientation() const noexcept {
    const double* q = data_->qpos + torso_qpos_ + 3;
    return {q[0], q[1], q[2], q[3]};
  }
  void set_torso(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) noexcept {
    double* x = data_->qpos + torso_qpos_;
    x[0] = p.x();
    x[1] = p.y();
    x[2] = p.z();
    x[3] = q.w();
    x[4] = q.x();
    x[5] = q.y();
    x[6] = q.z();
  }
  //! Site s (0: wheel centre, 1: foot 2, 2: foot 3, 3: Arm 4's end effector), ground frame (after a step
  //! or mj_kinematics).
  [[nodiscard]] Eigen::Vector3d site(std::size_t s) const noexcept {
    const double* p = data_->site_xpos + 3 * site_[s];
    return {p[0], p[1], p[2]};
  }
  //! A body's position by name (ground frame, m); zero when there is no such body. Not for the loop's hot path
  //! (a name lookup).
  [[nodiscard]] Eigen::Vector3d body_position(const char* name) const noexcept {
    const int b = mj_name2id(model_, mjOBJ_BODY, name);
    if (b < 0) return Eigen::Vector3d::Zero();
    const double* p = data_->xpos + 3 * b;
    return {p[0], p[1], p[2]};
  }
  //! Switches the weld `name` (body1 = b1, body2 = b2, anchor 0) on at the bodies' present relative pose:
  //! eq_data = (anchor 0, relpose = b2's pose in b1's frame, torquescale), so that nothing jumps. false if
  //! there is no such weld or body. (MuJoCo 2.x keeps eq_active in the model, 3.x in the data.)
  bool activate_weld(const char* name, const char* b1, const char* b2) noexcept {
    const int eq = mj_name2id(model_, mjOBJ_EQUALITY, name);
    const int i1 = mj_name2id(model_, mjOBJ_BODY, b1), i2 = mj_name2id(model_, mjOBJ_BODY, b2);
    if (eq < 0 || i1 < 0 || i2 < 0) return false;
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> r1(data_->xmat + 9 * i1);
    const Eigen::Map<const Eigen::Vector3d> x1(data_->xpos + 3 * i1), x2(data_->xpos + 3 * i2);
    const Eigen::Quaterniond q1(data_->xquat[4 * i1], data_->xquat[4 * i1 + 1], data_->xquat[4 * i1 + 2],
                                data_->xquat[4 * i1 + 3]);
    const Eigen::Quaterniond q2(data_->xquat[4 * i2], data_->xquat[4 * i2 + 1], data_->xquat[4 * i2 + 2],
                                data_->xquat[4 * i2 + 3]);
    const Eigen::Vector3d rel = r1.transpose() * (x2 - x1);
    const Eigen::Quaterniond rq = q1.conjugate() * q2;
    double* d = model_->eq_data + mjNEQDATA * eq;
    d[0] = d[1] = d[2] = 0.0;
    d[3] = rel.x();
    d[4] = rel.y();
    d[5] = rel.z();
    d[6] = rq.w();
    d[7] = rq.x();
    d[8] = rq.y();
    d[9] = rq.z();
    d[10] = 1.0;
#if mjVERSION_HEADER >= 300
    data_->eq_active[eq] = 1;
#else
    model_->eq_active[eq] = 1;
#endif
    return true;
  }
  //! Does the torso box touch the floor (a fall)?
  [[nodiscard]] bool torso_on_ground() const noexcept {
    for (int i = 0; i < data_->ncon; ++i) {
      const mjContact& c = data_->contact[i];
      if ((c.geom1 == torso_geom_ && c.geom2 == floor_geom_) || (c.geom2 == torso_geom_ && c.geom1 == floor_geom_)) {
        return true;
      }
    }
    return false;
  }

  void step() noexcept { mj_step(model_, data_); }
  void forward() noexcept { mj_forward(model_, data_); }
  [[nodiscard]] double time() const noexcept { return data_->time; }

 private:
  void reset() noexcept {
    if (data_ != nullptr) mj_deleteData(data_);
    if (model_ != nullptr) mj_deleteModel(model_);
    data_ = nullptr;
    model_ = nullptr;
  }

  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  std::array<int, robot::kJointCount> qpos_{}, dof_{}, actuator_{};
  std::array<int, 3> spring_qpos_{};
  std::array<int, 4> site_{};
  int torso_body_ = -1, torso_geom_ = -1, floor_geom_ = -1, torso_qpos_ = 0;
};

}  // namespace arms::mujoco
