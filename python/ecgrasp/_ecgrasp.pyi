"""ecgrasp: grasp planning that exploits environmental constraints (Eppner & Brock 2015)."""
import os
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

SceneLike = Union[Dict[str, Any], str, os.PathLike]

class PlanResult:
    """Plans, ECEs and timings of one depth image."""
    @property
    def plans(self) -> List[Dict[str, Any]]:
        """Each plan: ece_ids (list of int), grasp_kind (str), score (float); best first."""
    @property
    def eces(self) -> List[Dict[str, Any]]:
        """Each ECE: id, kind, center, rotation_quat_wxyz, half_extents_m, modes, force_N,
        torque_Nm (world frame, metres, newtons)."""
    @property
    def timings(self) -> Dict[str, float]:
        """Wall-clock seconds per stage."""
    def to_json(self) -> str:
        """plans.json, as ecgrasp-plan --out writes it."""

def plan(
    depth: npt.NDArray[Any],
    camera: Union[Dict[str, Any], Sequence[float]],
    object: Union[Dict[str, Any], Tuple[Sequence[float], Sequence[float], Sequence[float]]],
    *,
    depth_scale: Optional[float] = None,
    camera_pose: Optional[Dict[str, Any]] = None,
    hand_pose: Optional[Dict[str, Any]] = None,
    params: Optional[Dict[str, Any]] = None,
    robot_base: Optional[Dict[str, Any]] = None,
    urdf: Optional[Union[str, os.PathLike]] = None,
) -> PlanResult:
    """Plans grasps on a depth image.

    depth: 2-D array (height, width), uint16 in units of depth_scale or float32 in metres
    (0 or NaN invalid); any strides. camera: a dict like camera.json, or (fx, fy, cx, cy) with
    the size of `depth` and depth_scale 0.001. object: a dict like object.json, or (center,
    quaternion_wxyz, extents_m) in the world frame when the camera has a pose, else in the
    camera frame. camera_pose: {"translation", "rotation_quat_wxyz"}, the camera's pose in the
    world (overrides the camera dict's pose_world_camera). hand_pose: likewise, the hand's start
    in the world frame (default: ecgrasp-plan's). params: a dict like ecgrasp-plan --params.
    robot_base: likewise, the robot's base in the world frame: the default start pose is then
    one the arm stands at (ecgrasp-plan --robot-base); urdf: its URDF (default: the bundled
    WAM + BH-262).
    Raises ValueError on bad input, with the message ecgrasp-plan prints. The GIL is released
    while planning.
    """

def render(
    scene: SceneLike,
) -> Tuple[npt.NDArray[np.uint16], npt.NDArray[np.uint16], Dict[str, Any]]:
    """Renders a scene (a dict like scene.json, or its path) with its sensor model, as
    ecgrasp-render: depth (height, width) uint16 in units of the camera's depth_scale (0
    invalid), labels (height, width) uint16 (0 nothing, i + 1 primitive i, the last id the
    object), and the ground truth dict of ground_truth.json. Raises ValueError on a bad scene."""

def scene_camera(scene: SceneLike) -> Dict[str, Any]:
    """The scene's camera as camera.json (with pose_world_camera), for plan()."""

def scene_object(scene: SceneLike) -> Dict[str, Any]:
    """The scene's target object box as object.json (world frame), for plan()."""

def simulate(
    scene: SceneLike,
    plan_result: PlanResult,
    plan: int = 0,
    *,
    collision_check: bool = True,
    urdf: Optional[Union[str, os.PathLike]] = None,
    physics: Optional[Dict[str, Any]] = None,
) -> Dict[str, Any]:
    """Executes plan `plan` (0-based, as in plan_result.plans) on the simulated Barrett WAM +
    BH-262 in `scene`, as ecgrasp-sim --plans does: its hybrid automaton, the collision check
    of its free-space motions against the measured points (unless collision_check=False), then
    Bullet. plan_result must be planned on a rendering of `scene` with the scene's camera pose
    (scene_camera). Returns one entry of execution.json's "plans": outcome ("success",
    "failure", "unreachable", "collision"), reason, failed_mode, object_rise_m, slip_hold_m,
    finger_contacts, arm_contact, simulated_s, wall_s and modes. urdf: default the bundled
    wam7_bh262.urdf; physics: a dict like ecgrasp-sim --params (physics). The GIL is released."""

def default_urdf() -> str:
    """The bundled WAM 7-DOF + BH-262 URDF that simulate() uses by default."""

def read_depth_png(path: str) -> npt.NDArray[np.uint16]:
    """A 16-bit depth PNG as a (height, width) uint16 array."""
