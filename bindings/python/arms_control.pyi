# SPDX-License-Identifier: MIT
"""Type stubs of the Python module arms_control (bindings/python/src/*.cpp).

Units: angles rad, velocities rad/s, accelerations rad/s^2, torques Nm, times s, lengths m.
Enum values are the C++ enumerators without the leading k (None_ for kNone); `.text` and
to_string() give the library's description.
"""
import enum
from typing import Dict, List, Optional, Sequence, Tuple, overload

import numpy as np
import numpy.typing as npt

__version__: str
ASSUMED_ACCELERATION_LIMIT: float  # rad/s^2, every ARMS motor (an assumption, not Table I)
DEFAULT_BANDWIDTH: float  # rad/s, the default PSMC bandwidth w

ArrayLike = npt.ArrayLike
Arrays = Dict[str, np.ndarray]

class _Enum(enum.IntEnum):
    @property
    def text(self) -> str:
        """The library's description of this value (C++ to_string)."""

class ConfigError(_Enum):
    None_ = 0
    NotANumber = 1
    InfiniteRate = 2
    AngleRangeEmpty = 3
    VelocityMinNotNegative = 4
    VelocityMaxNotPositive = 5
    AccelerationMinNotNegative = 6
    AccelerationMaxNotPositive = 7
    TorqueMaxNotPositive = 8
    SamplePeriodNotPositive = 9
    SamplePeriodTooSmall = 10
    WeightNotPositive = 11
    BrakingHorizonTooLong = 12
    BelowResolution = 13
    UnknownMode = 14
    NotConfigured = 15
    WeightOutOfRange = 16
    MagnitudeTooLarge = 17

class TrajectoryMode(_Enum):
    Paper = 0  # eq. (1)-(3) of the paper (the default)
    NoOvershoot = 1  # a target lookahead between steps 1 and 2: steps are not overshot

class TrajectoryStatus(_Enum):
    Ok = 0
    OutsideAngleLimits = 1
    InfeasibleState = 2
    NonFiniteCommand = 3
    InvalidConfiguration = 4
    CommandOutOfRange = 5

class TargetKind(_Enum):
    None_ = 0
    Stop = 1
    Track = 2

class RateQpStatus(_Enum):
    Unmodified = 0
    Modified = 1
    Infeasible = 2

class RowKind(_Enum):
    VelocityLower = 0
    VelocityUpper = 1
    AccelerationLower = 2
    AccelerationUpper = 3

class PsmcConfigError(_Enum):
    None_ = 0
    NotANumber = 1
    InfiniteGain = 2
    NegativeGain = 3
    TorqueLimitNotPositive = 4
    SamplePeriodNotPositive = 5
    SamplePeriodInfinite = 6
    PidCoefficientNotPositive = 7
    PidCoefficientInfinite = 8
    SwitchingCoefficientInvalid = 9
    NotConfigured = 10

class PsmcStatus(_Enum):
    Ok = 0
    NonFiniteReference = 1
    NonFiniteMeasurement = 2
    NumericalOverflow = 3
    InvalidConfiguration = 4

class JointConfigError(_Enum):
    None_ = 0
    TrajectoryInvalid = 1
    ControllerInvalid = 2
    DecimationInvalid = 3
    NotConfigured = 4

class ReferenceHold(_Enum):
    Linear = 0
    ZeroOrder = 1

class PlantError(_Enum):
    None_ = 0
    NotFinite = 1
    InertiaNotPositive = 2
    NegativeParameter = 3
    StepNotPositive = 4
    WallTooStiff = 5

class WallSide(enum.IntEnum):
    Below = 0
    Above = 1

class IkStatus(_Enum):
    Ok = 0
    Unreachable = 1
    JointLimit = 2
    InvalidTarget = 3

class RobotConfigError(_Enum):
    None_ = 0
    NotConfigured = 1
    DecimationInvalid = 2
    JointInvalid = 3
    KinematicsInvalid = 4
    EncoderCheckInvalid = 5
    StaleCheckInvalid = 6
    KinematicsLimitsWider = 7
    StartNotFinite = 8
    WheelFrameInvalid = 9

class ParseStatus(_Enum):
    Ok = 0
    MissingHeader = 1
    UnknownColumn = 2
    BadHeader = 3
    FieldCount = 4
    NotNumeric = 5
    NotFinite = 6
    TimeNotIncreasing = 7
    NoKeyframes = 8
    StreamError = 9
    OutOfRange = 10
    SlopeTooLarge = 11

class KeyframeError(_Enum):
    None_ = 0
    NotFinite = 1
    TimeNotIncreasing = 2
    OutOfRange = 3
    SlopeTooLarge = 4

def to_string(value: _Enum) -> str:
    """The library's description of a status or error value (C++ to_string)."""

class JointLimits:
    """Limits of one joint (rad, rad/s, rad/s^2, Nm). A plain record: validate() says what is wrong."""
    angle_min: float  # rad (-inf: none)
    angle_max: float  # rad (+inf: none)
    velocity_min: float  # rad/s, < 0
    velocity_max: float  # rad/s, > 0
    acceleration_min: float  # rad/s^2, < 0
    acceleration_max: float  # rad/s^2, > 0
    torque_max: float  # Nm, > 0 (inf: none)
    def __init__(self, angle_min: float = ..., angle_max: float = ..., velocity_min: float = -1.0,
                 velocity_max: float = 1.0, acceleration_min: float = -1.0, acceleration_max: float = 1.0,
                 torque_max: float = ...) -> None: ...
    def has_angle_limits(self) -> bool: ...
    def validate(self) -> ConfigError: ...

class TrajectorySettings:
    """T (s), QP weights w1, w2 in [1e-6, 1e6], mode."""
    period: float  # s
    w1: float
    w2: float
    mode: TrajectoryMode
    def __init__(self, period: float = 0.0005, w1: float = 1.0, w2: float = 1.0,
                 mode: TrajectoryMode = TrajectoryMode.Paper) -> None: ...
    def validate(self, limits: JointLimits) -> ConfigError: ...
    def range(self, limits: JointLimits) -> float:
        """The joint's range R, rad: finite commands beyond +-R are clamped."""

class JointSpec:
    """One row of Table I (with the library's assumed acceleration limits and inertia)."""
    @property
    def name(self) -> str: ...
    @property
    def limits(self) -> JointLimits: ...
    @property
    def motor(self) -> str: ...
    @property
    def inertia(self) -> float:
        """Assumed effective inertia at the joint, kg m^2."""
    def default_gains(self) -> PsmcGains: ...

def joints() -> List[JointSpec]:
    """The 12 ARMS motors in the order of Table I (theta11 ... theta42, theta_w)."""
def joint(name: str) -> JointSpec:
    """One motor by name ("theta32", "theta_w" or "wheel"); ValueError if unknown."""

class TrajectorySample:
    phi_ref: float  # rad, step 1's output
    theta_ref: float  # rad, the final reference (two samples behind the command)
    velocity: float  # rad/s
    acceleration: float  # rad/s^2
    status: TrajectoryStatus
    active_rows: int  # bit 4 h + RowKind
    modified: bool
    braking: bool
    target: TargetKind
    target_limited: bool

class TrajectorySampleFloat(TrajectorySample): ...

class JointTrajectoryModifier:
    """Steps 1 + 2 of the trajectory modification (float64). ValueError on invalid limits/settings.
    Not thread-safe: one object per thread (run() releases the GIL)."""
    def __init__(self, limits: JointLimits, settings: TrajectorySettings = ..., angle: float = 0.0) -> None: ...
    def step(self, cmd: float) -> TrajectorySample:
        """theta_cmd[k] (rad) in, theta_ref[k] out."""
    def run(self, cmd: ArrayLike) -> Arrays:
        """The whole 1-D command array (rad) in one C++ loop without the GIL, from the current state.
        Keys: theta_ref, phi_ref (rad), velocity (rad/s), acceleration (rad/s^2): float64;
        active_rows: uint32; modified, braking: bool; status: uint8 (TrajectoryStatus values).
        Bit-identical to calling step() on each element."""
    def reset(self, angle: float) -> TrajectoryStatus: ...
    @property
    def reference(self) -> float: ...
    @property
    def velocity(self) -> float: ...
    @property
    def range(self) -> float: ...
    @property
    def mode(self) -> TrajectoryMode: ...

class JointTrajectoryModifierFloat(JointTrajectoryModifier):
    """The same in float32 (limits and settings converted; run() returns float32 arrays)."""
    def step(self, cmd: float) -> TrajectorySampleFloat: ...

class RateQpSolution:
    @property
    def phi(self) -> Tuple[float, float, float]: ...
    active_rows: int
    status: RateQpStatus

def solve_rate_qp(command: Sequence[float], ref1: float, ref2: float, step_min: float, step_max: float,
                  curvature_min: float, curvature_max: float,
                  weight: Sequence[float] = (1.0, 1.0, 1.0)) -> RateQpSolution:
    """Step 1's QP (eq. (2)) exactly: command = (theta_cmd[k-2], theta_cmd[k-1], theta_cmd[k]) rad,
    ref1/ref2 = theta_ref[k-1]/theta_ref[k-2] rad, step bounds T vmin < 0 < T vmax (rad),
    curvature bounds T^2 amin < 0 < T^2 amax (rad), weight = (1, w1, w2), each in [1e-6, 1e6]
    (ValueError otherwise)."""

class PsmcGains:
    """eq. (4): M kg m^2, B Nm s/rad, K Nm/rad, L Nm/(rad s), J s^2, H s, F Nm."""
    M: float
    B: float
    K: float
    L: float
    J: float
    H: float
    F: float
    def __init__(self, M: float = 0.0, B: float = 0.0, K: float = 0.0, L: float = 0.0, J: float = 0.0,
                 H: float = 0.0, F: float = ...) -> None: ...
    def validate(self, period: float) -> PsmcConfigError: ...
    def pid_coefficient(self, period: float) -> float: ...
    def switching_coefficient(self, period: float) -> float: ...

def tune_psmc(inertia: float, bandwidth: float, recovery_time: float = 0.0, torque_limit: float = ...) -> PsmcGains:
    """B = 3 M w, K = 3 M w^2, L = M w^3, H = recovery_time (<= 0: 3/w), J = H^2/4, F = torque_limit."""

class PsmcSample:
    tau: float  # Nm, |tau| <= F
    proxy: float  # rad
    sigma: float  # rad
    status: PsmcStatus
    saturated: bool

class Psmc:
    """Discrete PSMC of one joint (eq. (4)). ValueError on invalid gains or period."""
    def __init__(self, gains: PsmcGains, period: float = 0.00025, measured_angle: float = 0.0) -> None: ...
    def step(self, theta: float, reference: float) -> PsmcSample: ...
    def run(self, theta: ArrayLike, reference: ArrayLike) -> Arrays:
        """Keys: tau (Nm), proxy, sigma (rad), saturated (bool), status (uint8: PsmcStatus values)."""
    @overload
    def reset(self, measured_angle: float) -> PsmcStatus: ...
    @overload
    def reset(self, measured_angle: float, reference: float) -> PsmcStatus: ...
    @property
    def gains(self) -> PsmcGains: ...
    @property
    def period(self) -> float: ...
    @property
    def proxy(self) -> float: ...
    @property
    def torque(self) -> float: ...
    @property
    def integral(self) -> float: ...
    @property
    def pid_coefficient(self) -> float: ...
    @property
    def switching_coefficient(self) -> float: ...

class JointPlantParams:
    inertia: float  # kg m^2
    viscous: float  # Nm s/rad
    coulomb: float  # Nm
    gravity: float  # Nm (m g l)
    gravity_offset: float  # rad
    wall_stiffness: float  # Nm/rad
    wall_damping: float  # Nm s/rad
    wall_angle: float  # rad
    wall_side: WallSide
    dt: float  # s
    substeps: int
    def __init__(self) -> None: ...
    def validate(self) -> PlantError: ...

class JointPlant:
    """The mock joint. ValueError on invalid parameters."""
    def __init__(self, params: JointPlantParams = ..., angle: float = 0.0, velocity: float = 0.0) -> None: ...
    def step(self, tau: float) -> None: ...
    def set_wall(self, active: bool) -> None: ...
    @property
    def wall_active(self) -> bool: ...
    @property
    def angle(self) -> float: ...
    @property
    def velocity(self) -> float: ...
    @property
    def time(self) -> float: ...
    @property
    def wall_torque(self) -> float: ...

class JointControllerConfig:
    limits: JointLimits
    trajectory: TrajectorySettings
    gains: PsmcGains
    decimation: int  # N = T / Tc
    hold: ReferenceHold
    def __init__(self, limits: JointLimits, trajectory: TrajectorySettings, gains: PsmcGains,
                 decimation: int = 2, hold: ReferenceHold = ReferenceHold.Linear) -> None: ...
    def controller_period(self) -> float: ...
    def applied_gains(self) -> PsmcGains: ...
    def validate(self) -> JointConfigError: ...

class JointController:
    """Trajectory every T, hold, PSMC every Tc. ValueError on an invalid configuration."""
    def __init__(self, config: JointControllerConfig, measured_angle: float = 0.0) -> None: ...
    def update_reference(self, cmd: float) -> TrajectorySample: ...
    def control(self, theta: float) -> PsmcSample: ...
    @property
    def held_reference(self) -> float: ...
    def run(self, cmd: ArrayLike, theta: Optional[ArrayLike] = None, plant: Optional[JointPlant] = None,
            wall: Optional[ArrayLike] = None) -> Arrays:
        """Open loop (theta (n,) or (n, N), rad) or closed loop (plant, optional wall per row).
        Keys: the trajectory arrays of JointTrajectoryModifier.run, tau (Nm), proxy, theta (rad),
        psmc_status (uint8), saturated (bool) per row; tau_c, theta_c, reference_c (n, N)."""
    @property
    def config(self) -> JointControllerConfig: ...
    @property
    def trajectory(self) -> JointTrajectoryModifier: ...
    @property
    def psmc(self) -> Psmc: ...

def fk(arm: int, q: ArrayLike) -> np.ndarray:
    """ARMS arm 1-4 (torso frame). q (dof,) or (n, dof), rad. Arm 1: (x, y, z m, heading rad);
    arms 2, 3: foot (x, y, z) m; arm 4: end-effector (x, y, z) m."""
def ik(arm: int, target: ArrayLike, current: Optional[ArrayLike] = None, branch: int = -1) -> Arrays:
    """Rows of targets (fk's layout), each answer the next row's current. Keys: q (rad), status
    (uint8: IkStatus values), branch, feasible_branches (uint8), singular (bool), error (m),
    heading_error (rad, arm 1)."""
def jacobian(arm: int, q: ArrayLike) -> np.ndarray:
    """Arm 1 (4, 3); arms 2, 3 (3, 3); arm 4 (6, 2): tip m/rad then angular velocity rad/rad."""

SCENARIO_COLUMNS: List[str]  # t, a1x, a1y, a1z, a1h, a2x ... a4z, wheel_rate

class Scenario:
    """Keyframes: t (s) and 14 channels a1x a1y a1z (m) a1h (rad) a2x..a4z (m) wheel_rate (rad/s)."""
    @staticmethod
    def from_array(keyframes: ArrayLike) -> Scenario:
        """(n, 15) array; ValueError naming the keyframe, the field and the KeyframeError."""
    def keyframes(self) -> np.ndarray: ...
    def to_csv(self) -> str: ...
    def __len__(self) -> int: ...
    @property
    def start_time(self) -> float: ...
    @property
    def end_time(self) -> float: ...

def read_scenario(text: str) -> Scenario:
    """Scenario CSV text; ValueError naming the line, the field and the ParseStatus of bad input."""
def read_scenario_file(path: str) -> Scenario:
    """A scenario CSV file; ValueError as read_scenario (ParseStatus.StreamError for a failed read)."""

class ScenarioSampler:
    def __init__(self, scenario: Scenario, initial_wheel_angle: float = 0.0, project_arm4: bool = True) -> None: ...
    def sample(self, t: ArrayLike) -> Arrays:
        """Keys: command (n, 14): a1x a1y a1z (m) a1h (rad) a2x..a4z (m) wheel_angle (rad); wheel_rate (n,) rad/s."""
    @property
    def start_time(self) -> float: ...
    @property
    def end_time(self) -> float: ...

class RobotController:
    """The 12-motor ARMS controller with the library's defaults. ValueError for non-finite start angles
    (RobotConfigError.StartNotFinite, naming the motor)."""
    def __init__(self, measured: ArrayLike) -> None:
        """measured: 12 encoder angles, rad, in the order of joints()."""
    def update(self, command: ArrayLike) -> Arrays:
        """Every T: a command (14,) -> current, previous (12,) rad and faults (12,) uint32."""
    def control(self, measured: ArrayLike) -> Arrays:
        """Every Tc: 12 angles (rad) -> tau (12,) Nm, reference (12,) rad, faults (12,), any (int)."""

def end_effector(pose: ArrayLike, q4: ArrayLike) -> Tuple[np.ndarray, np.ndarray]:
    """Arm 4's end-effector (ground frame) for the torso pose (6,: x, y, height m; yaw, pitch, roll rad)
    and theta41, theta42 (rad): (position (3,) m, unit pointing (3,))."""
def torso_ik(pose: ArrayLike, contacts: ArrayLike, current: ArrayLike) -> Arrays:
    """Whole body, direct. contacts (10,): wheel contact x, y, z (m), wheel heading (rad), foot2, foot3 (m);
    current (11,) rad. Keys: q (11,), arm_status (3,), status, singular, contact_error, heading_error."""
def whole_body_solve(contacts: ArrayLike, position: ArrayLike, pointing: ArrayLike, start_pose: ArrayLike,
                     start_q: ArrayLike) -> Arrays:
    """Whole body, inverse (releases the GIL). Keys: pose (6,), q (11,), status (int), status_text,
    position_error (m), pointing_error (rad), contact_error (m), heading_error (rad), iterations."""

class PsmcSampleFloat(PsmcSample): ...

class PsmcFloat(Psmc):
    """The same in float32 (the gains converted; run() takes and returns float32 arrays)."""
    def step(self, theta: float, reference: float) -> PsmcSampleFloat: ...
