// SPDX-License-Identifier: MIT
//! @file
//! Every status and error enum of the library as a Python enum (pybind11
//! `enum_`), named as in C++ without the leading `k` (`ConfigError.AngleRangeEmpty`
//! is `arms::ConfigError::kAngleRangeEmpty`, same integer value), with the
//! library's own description as `.text` and as `arms_control.to_string(value)`.
#include "arms/config.hpp"

#include <initializer_list>
#include <utility>

#include "arms/control/joint_config.hpp"
#include "arms/control/psmc.hpp"
#include "arms/control/reference_hold.hpp"
#include "arms/kinematics/ik_status.hpp"
#include "arms/motion/scenario.hpp"
#include "arms/motion/scenario_csv.hpp"
#include "arms/qp/rate_qp.hpp"
#include "arms/robot/robot_parameters.hpp"
#include "arms/sim/joint_plant.hpp"
#include "arms/trajectory/joint_limits.hpp"
#include "arms/trajectory/joint_trajectory_modifier.hpp"
#include "arms/trajectory/target_lookahead.hpp"
#include "common.hpp"

namespace arms_python {
namespace {

template <typename E>
void bind_text(py::module_& m, py::enum_<E>& e) {
  e.def_property_readonly("text", [](E v) { return to_string(v); },
                          "The library's description of this value (C++ to_string).");
  m.def("to_string", [](E v) { return to_string(v); }, py::arg("value"),
        "The library's description of a status or error value (C++ to_string).");
}

template <typename E, bool kHasText = true>
void bind_enum(py::module_& m, const char* name, const char* doc,
               std::initializer_list<std::pair<const char*, E>> values) {
  py::enum_<E> e(m, name, doc);
  for (const auto& [value_name, value] : values) e.value(value_name, value);
  if constexpr (kHasText) bind_text(m, e);
}

}  // namespace

void bind_enums(py::module_& m) {
  using arms::ConfigError;
  bind_enum<ConfigError>(m, "ConfigError", "Why joint limits or trajectory settings were rejected (None_: valid).",
                         {{"None_", ConfigError::kNone},
                          {"NotANumber", ConfigError::kNotANumber},
                          {"InfiniteRate", ConfigError::kInfiniteRate},
                          {"AngleRangeEmpty", ConfigError::kAngleRangeEmpty},
                          {"VelocityMinNotNegative", ConfigError::kVelocityMinNotNegative},
                          {"VelocityMaxNotPositive", ConfigError::kVelocityMaxNotPositive},
                          {"AccelerationMinNotNegative", ConfigError::kAccelerationMinNotNegative},
                          {"AccelerationMaxNotPositive", ConfigError::kAccelerationMaxNotPositive},
                          {"TorqueMaxNotPositive", ConfigError::kTorqueMaxNotPositive},
                          {"SamplePeriodNotPositive", ConfigError::kSamplePeriodNotPositive},
                          {"SamplePeriodTooSmall", ConfigError::kSamplePeriodTooSmall},
                          {"WeightNotPositive", ConfigError::kWeightNotPositive},
                          {"BrakingHorizonTooLong", ConfigError::kBrakingHorizonTooLong},
                          {"BelowResolution", ConfigError::kBelowResolution},
                          {"UnknownMode", ConfigError::kUnknownMode},
                          {"NotConfigured", ConfigError::kNotConfigured},
                          {"WeightOutOfRange", ConfigError::kWeightOutOfRange},
                          {"MagnitudeTooLarge", ConfigError::kMagnitudeTooLarge}});
  using arms::TrajectoryMode;
  bind_enum<TrajectoryMode>(m, "TrajectoryMode",
                            "Paper: eq. (1)-(3) (the default). NoOvershoot: a target lookahead between steps 1 and 2.",
                            {{"Paper", TrajectoryMode::kPaper}, {"NoOvershoot", TrajectoryMode::kNoOvershoot}});
  using arms::TrajectoryStatus;
  bind_enum<TrajectoryStatus>(m, "TrajectoryStatus", "What happened to one trajectory sample, worst first.",
                              {{"Ok", TrajectoryStatus::kOk},
                               {"OutsideAngleLimits", TrajectoryStatus::kOutsideAngleLimits},
                               {"InfeasibleState", TrajectoryStatus::kInfeasibleState},
                               {"NonFiniteCommand", TrajectoryStatus::kNonFiniteCommand},
                               {"InvalidConfiguration", TrajectoryStatus::kInvalidConfiguration},
                               {"CommandOutOfRange", TrajectoryStatus::kCommandOutOfRange}});
  using arms::TargetKind;
  bind_enum<TargetKind>(m, "TargetKind", "NoOvershoot mode: the target model the lookahead used.",
                        {{"None_", TargetKind::kNone}, {"Stop", TargetKind::kStop}, {"Track", TargetKind::kTrack}});
  using arms::qp::RateQpStatus;
  bind_enum<RateQpStatus>(m, "RateQpStatus", "Outcome of one rate-QP solve.",
                          {{"Unmodified", RateQpStatus::kUnmodified},
                           {"Modified", RateQpStatus::kModified},
                           {"Infeasible", RateQpStatus::kInfeasible}});
  using arms::qp::RowKind;
  bind_enum<RowKind>(m, "RowKind", "Which bound of a QP row; row h of kind k has bit 4 h + k in active_rows.",
                     {{"VelocityLower", RowKind::kVelocityLower},
                      {"VelocityUpper", RowKind::kVelocityUpper},
                      {"AccelerationLower", RowKind::kAccelerationLower},
                      {"AccelerationUpper", RowKind::kAccelerationUpper}});
  using arms::PsmcConfigError;
  bind_enum<PsmcConfigError>(m, "PsmcConfigError", "Why PSMC gains were rejected (None_: valid).",
                             {{"None_", PsmcConfigError::kNone},
                              {"NotANumber", PsmcConfigError::kNotANumber},
                              {"InfiniteGain", PsmcConfigError::kInfiniteGain},
                              {"NegativeGain", PsmcConfigError::kNegativeGain},
                              {"TorqueLimitNotPositive", PsmcConfigError::kTorqueLimitNotPositive},
                              {"SamplePeriodNotPositive", PsmcConfigError::kSamplePeriodNotPositive},
                              {"SamplePeriodInfinite", PsmcConfigError::kSamplePeriodInfinite},
                              {"PidCoefficientNotPositive", PsmcConfigError::kPidCoefficientNotPositive},
                              {"PidCoefficientInfinite", PsmcConfigError::kPidCoefficientInfinite},
                              {"SwitchingCoefficientInvalid", PsmcConfigError::kSwitchingCoefficientInvalid},
                              {"NotConfigured", PsmcConfigError::kNotConfigured}});
  using arms::PsmcStatus;
  bind_enum<PsmcStatus>(m, "PsmcStatus", "What happened to one PSMC sample, worst first.",
                        {{"Ok", PsmcStatus::kOk},
                         {"NonFiniteReference", PsmcStatus::kNonFiniteReference},
                         {"NonFiniteMeasurement", PsmcStatus::kNonFiniteMeasurement},
                         {"NumericalOverflow", PsmcStatus::kNumericalOverflow},
                         {"InvalidConfiguration", PsmcStatus::kInvalidConfiguration}});
  using arms::JointConfigError;
  bind_enum<JointConfigError>(m, "JointConfigError", "Why a joint controller configuration was rejected.",
                              {{"None_", JointConfigError::kNone},
                               {"TrajectoryInvalid", JointConfigError::kTrajectoryInvalid},
                               {"ControllerInvalid", JointConfigError::kControllerInvalid},
                               {"DecimationInvalid", JointConfigError::kDecimationInvalid},
                               {"NotConfigured", JointConfigError::kNotConfigured}});
  using arms::ReferenceHold;
  bind_enum<ReferenceHold>(m, "ReferenceHold", "How the reference is held between two trajectory samples.",
                           {{"Linear", ReferenceHold::kLinear}, {"ZeroOrder", ReferenceHold::kZeroOrder}});
  using arms::sim::PlantError;
  bind_enum<PlantError>(m, "PlantError", "Why mock-joint parameters were rejected (None_: valid).",
                        {{"None_", PlantError::kNone},
                         {"NotFinite", PlantError::kNotFinite},
                         {"InertiaNotPositive", PlantError::kInertiaNotPositive},
                         {"NegativeParameter", PlantError::kNegativeParameter},
                         {"StepNotPositive", PlantError::kStepNotPositive},
                         {"WallTooStiff", PlantError::kWallTooStiff}});
  using arms::sim::WallSide;
  bind_enum<WallSide, false>(m, "WallSide", "Which side of the wall angle is blocked.",
                      {{"Below", WallSide::kBelow}, {"Above", WallSide::kAbove}});
  using arms::kinematics::IkStatus;
  bind_enum<IkStatus>(m, "IkStatus", "Outcome of one inverse-kinematics solve.",
                      {{"Ok", IkStatus::kOk},
                       {"Unreachable", IkStatus::kUnreachable},
                       {"JointLimit", IkStatus::kJointLimit},
                       {"InvalidTarget", IkStatus::kInvalidTarget}});
  using arms::robot::RobotConfigError;
  bind_enum<RobotConfigError>(m, "RobotConfigError", "Why the robot's parameters or start angles were rejected (None_: valid).",
                              {{"None_", RobotConfigError::kNone},
                               {"NotConfigured", RobotConfigError::kNotConfigured},
                               {"DecimationInvalid", RobotConfigError::kDecimationInvalid},
                               {"JointInvalid", RobotConfigError::kJointInvalid},
                               {"KinematicsInvalid", RobotConfigError::kKinematicsInvalid},
                               {"EncoderCheckInvalid", RobotConfigError::kEncoderCheckInvalid},
                               {"StaleCheckInvalid", RobotConfigError::kStaleCheckInvalid},
                               {"KinematicsLimitsWider", RobotConfigError::kKinematicsLimitsWider},
                               {"StartNotFinite", RobotConfigError::kStartNotFinite},
                               {"WheelFrameInvalid", RobotConfigError::kWheelFrameInvalid}});
  using arms::motion::ParseStatus;
  bind_enum<ParseStatus>(m, "ParseStatus", "What went wrong while reading a scenario CSV (Ok: parsed).",
                         {{"Ok", ParseStatus::kOk},
                          {"MissingHeader", ParseStatus::kMissingHeader},
                          {"UnknownColumn", ParseStatus::kUnknownColumn},
                          {"BadHeader", ParseStatus::kBadHeader},
                          {"FieldCount", ParseStatus::kFieldCount},
                          {"NotNumeric", ParseStatus::kNotNumeric},
                          {"NotFinite", ParseStatus::kNotFinite},
                          {"TimeNotIncreasing", ParseStatus::kTimeNotIncreasing},
                          {"NoKeyframes", ParseStatus::kNoKeyframes},
                          {"StreamError", ParseStatus::kStreamError},
                          {"OutOfRange", ParseStatus::kOutOfRange},
                          {"SlopeTooLarge", ParseStatus::kSlopeTooLarge}});
  using arms::motion::KeyframeError;
  bind_enum<KeyframeError>(m, "KeyframeError", "Why a keyframe could not be added to a scenario (None_: added).",
                           {{"None_", KeyframeError::kNone},
                            {"NotFinite", KeyframeError::kNotFinite},
                            {"TimeNotIncreasing", KeyframeError::kTimeNotIncreasing},
                            {"OutOfRange", KeyframeError::kOutOfRange},
                            {"SlopeTooLarge", KeyframeError::kSlopeTooLarge}});
}

}  // namespace arms_python
