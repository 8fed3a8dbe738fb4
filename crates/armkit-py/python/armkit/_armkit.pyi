"""Type stubs of armkit's native module. Units SI and radians; a pose ``a_t_b`` is the 4x4
row-major float64 transform of frame ``b`` in frame ``a``; 6-D vectors are linear first.
Every function of ``q`` of shape (nq,) also takes a batch (N, nq) (results stacked along a
first axis of length N, computed with the GIL released on ``threads`` workers, one workspace
each; ``data`` is then left untouched). Arrays: float64 in any memory order; integer and
float32 input is converted; bool, complex, str and object input raises TypeError."""

from os import PathLike
from typing import Any, Optional, Sequence, Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

F64 = NDArray[np.float64]
Frame = Union[str, int]
Path = Union[str, PathLike]

class Error(Exception):
    """Base class of every error armkit raises."""

class InputError(Error, ValueError):
    """Bad input: shape, length, NaN/inf, unknown frame/joint, non-rigid matrix."""

class ModelError(Error):
    """A model that cannot be loaded or does not support the call."""

class PlanningError(Error):
    """Collision geometry that cannot be used, or a planner failure that is not a status."""

class TrajectoryError(Error):
    """Trajectory input that cannot be timed."""

class CalibrationError(Error):
    """Hand-eye data that cannot be calibrated (too few poses, unobservable motion)."""

class Model:
    """Immutable robot model; share it between threads. Fixed joints are folded into frames,
    so nq == nv and q[i] drives joint i."""
    @staticmethod
    def from_urdf(path: Path, package_dirs: Union[None, Path, Sequence[Path]] = None,
                  tip: Optional[str] = None, lock: Optional[Sequence[str]] = None) -> Model:
        """URDF; package:// URIs resolve against the package dirs (each tried as DIR/NAME/REST,
        then DIR/REST), then $ROS_PACKAGE_PATH; `tip` cuts the chain at that link; `lock` fixes
        joints at zero."""
    @staticmethod
    def preset(name: str) -> Model: ...
    @staticmethod
    def presets() -> list[str]: ...
    @staticmethod
    def from_dh_toml(path: Path) -> Model: ...
    def create_data(self) -> Data: ...
    def frame_id(self, name: str) -> int: ...
    def joint_id(self, name: str) -> int: ...
    def ik_family(self, frame: Optional[Frame] = None) -> str:
        """"ur", "spherical_wrist" or "numeric"."""
    name: str
    nq: int
    nv: int
    joint_names: list[str]
    frames: list[str]
    tip_frame: str
    lower_limits: F64
    """(nq,) [rad or m]"""
    upper_limits: F64
    velocity_limits: F64
    """(nq,) [rad/s or m/s]"""
    effort_limits: F64
    """(nq,) [N m or N]"""
    gravity: F64
    """(3,) [m/s^2] in the base frame"""
    has_inertias: bool
    warnings: list[str]

class Data:
    """Workspace of one model for one thread."""
    joint_placements: F64
    """(nv, 4, 4) world_t_joint after the last forward kinematics"""

def forward_kinematics(model: Model, data: Data, q: ArrayLike, threads: int = 1) -> F64:
    """world_t_joint of every joint: (nv, 4, 4) or (N, nv, 4, 4)."""
def frame_placement(model: Model, data: Data, frame: Frame, q: Optional[ArrayLike] = None,
                    threads: int = 1) -> F64:
    """world_t_frame (4, 4) from the last forward kinematics, or of q ((N, 4, 4) for a batch)."""
def frame_jacobian(model: Model, data: Data, q: ArrayLike, frame: Frame,
                   reference: str = "local_world_aligned", threads: int = 1) -> F64:
    """(6, nv), linear rows first; reference "world", "local" or "local_world_aligned"."""
def rnea(model: Model, data: Data, q: ArrayLike, v: ArrayLike, a: ArrayLike, threads: int = 1) -> F64:
    """tau [N m] = M(q) a + C(q, v) v + g(q)."""
def crba(model: Model, data: Data, q: ArrayLike, threads: int = 1) -> F64:
    """M(q), (nv, nv), both triangles [kg m^2]."""
def aba(model: Model, data: Data, q: ArrayLike, v: ArrayLike, tau: ArrayLike, threads: int = 1) -> F64:
    """Joint accelerations [rad/s^2] for torques tau."""
def gravity(model: Model, data: Data, q: ArrayLike, threads: int = 1) -> F64:
    """g(q) [N m]."""
def nonlinear_effects(model: Model, data: Data, q: ArrayLike, v: ArrayLike, threads: int = 1) -> F64:
    """C(q, v) v + g(q) [N m]."""
def coriolis_matrix(model: Model, data: Data, q: ArrayLike, v: ArrayLike, threads: int = 1) -> F64:
    """C(q, v), (nv, nv)."""
def ik(model: Model, pose: ArrayLike, all: bool = True, seed: Optional[ArrayLike] = None,
       frame: Optional[Frame] = None, equivalents: bool = False, numeric_starts: int = 1,
       threads: int = 1) -> Any:
    """(solutions (k, nq), status) for pose = base_t_frame (4, 4) [m]; status "ok",
    "unreachable", "outside_limits" or "not_converged". Solutions inside the limits, nearest
    the seed first; all=False keeps the nearest; equivalents adds every 2*pi-equivalent. A
    batch (N, 4, 4) gives a list of N tuples (seed (nq,) or (N, nq))."""

class Scene:
    """Obstacles in the world frame."""
    def __init__(self) -> None: ...
    @staticmethod
    def from_mbm(source: Union[dict, str, Path], mesh_dir: Optional[Path] = None) -> Scene:
        """MotionBenchMaker scene/problem: dict, JSON text or file path."""
    def add_box(self, half_extents: ArrayLike, pose: Optional[ArrayLike] = None, name: Optional[str] = None) -> str:
        """half_extents (3,) [m]; pose world_t_box (4, 4); returns the name."""
    def add_sphere(self, radius: float, pose: Optional[ArrayLike] = None, name: Optional[str] = None) -> str: ...
    def add_cylinder(self, radius: float, length: float, pose: Optional[ArrayLike] = None,
                     name: Optional[str] = None) -> str:
        """Axis along the pose's local z, centred [m]."""
    def remove(self, name: str) -> None: ...
    names: list[str]
    def __len__(self) -> int: ...

class SceneChecker:
    """A robot's checker prepared for one scene."""
    def check(self, q: ArrayLike) -> bool:
        """Free of robot-scene and self collision (joint limits not checked)."""
    def check_many(self, qs: ArrayLike, threads: int = 1) -> NDArray[np.bool_]:
        """check of every row of qs (N, nq)."""

class PlanningRobot:
    """Model + collision geometry (+ self-collision tables cached under $ARMKIT_CACHE_DIR,
    $XDG_CACHE_HOME/armkit or ~/.cache/armkit)."""
    def __init__(self, model: Model, srdf: Optional[Path] = None) -> None: ...
    @staticmethod
    def from_urdf(urdf: Path, srdf: Optional[Path] = None,
                  package_dirs: Union[None, Path, Sequence[Path]] = None) -> PlanningRobot: ...
    model: Model
    is_spherized: bool
    def checker(self, scene: Scene) -> SceneChecker: ...
    def check(self, q: ArrayLike, scene: Scene) -> bool:
        """Prepares a checker per call; use checker(scene) for many checks."""

class PlanResult:
    status: str
    """"exact", "timeout", "approximate", "invalid_start" or "invalid_goal"."""
    ok: bool
    path: F64
    """(k, nq) waypoints [rad], straight joint-space segments verified at 1/128 rad."""
    goal_index: Optional[int]
    planning_time_us: float
    simplify_time_us: float
    verify_time_us: float
    path_length: float
    """[rad]"""
    path_length_initial: float
    collision_checks: int
    iterations: int
    repaired_segments: int

def plan(robot: PlanningRobot, scene: Scene, start: ArrayLike, goals: ArrayLike,
         planner: str = "rrtconnect", time_limit: float = 1.0, seed: int = 0,
         simplify: bool = True) -> PlanResult:
    """start (nq,), goals (nq,) or (k, nq); planner "rrt", "rrtstar", "rrtconnect";
    time_limit [s]. Runs with the GIL released."""
def plan_many(robot: PlanningRobot, problems: Sequence[Any], threads: int = 1,
              planner: str = "rrtconnect", time_limit: float = 1.0, seed: int = 0,
              simplify: bool = True) -> list[PlanResult]:
    """problems: (scene, start, goals) tuples or dicts with those keys."""

class Trajectory:
    duration: float
    """[s]"""
    dof: int
    def sample(self, t: ArrayLike) -> tuple[F64, F64, F64]:
        """(q [rad], v [rad/s], a [rad/s^2]) at t [s] (number or (T,)), clamped."""

def time_optimal(path: ArrayLike, v_max: ArrayLike, a_max: ArrayLike, grid_points: int = 1000) -> Trajectory:
    """TOPP-RA rest-to-rest along the natural cubic spline through path (N, n) [rad]
    (chord-length knots) under v_max [rad/s] and a_max [rad/s^2] (n,)."""
def cubic_spline(times: ArrayLike, waypoints: ArrayLike, clamped: bool = False) -> Trajectory:
    """Through waypoints (N, n) at times (N,) [s]; natural or clamped (zero end velocities)."""

class HandEyeResult:
    X: F64
    """gripper_t_camera (eye-in-hand) or base_t_camera (eye-to-hand), (4, 4) [m]."""
    target: F64
    """base_t_target (eye-in-hand) or gripper_t_target (eye-to-hand)."""
    method: str
    rot_rms_deg: float
    trans_rms_mm: float
    rejected: list[int]

def calibrate_hand_eye(robot_poses: ArrayLike, camera_poses: ArrayLike, method: str = "refine",
                       robust: bool = False, eye_to_hand: bool = False) -> HandEyeResult:
    """A X = X B from robot_poses (N, 4, 4) = base_t_gripper and camera_poses (N, 4, 4) =
    camera_t_target; method "seed", "tsai", "park", "daniilidis" or "refine"."""
