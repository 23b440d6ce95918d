"""ecgrasp: grasp planning that exploits environmental constraints (Eppner & Brock 2015)."""
from typing import Any, Dict, List, Optional

import numpy as np
import numpy.typing as npt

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
    camera: Dict[str, Any],
    object: Dict[str, Any],
    *,
    depth_scale: Optional[float] = None,
    hand_pose: Optional[Dict[str, Any]] = None,
    params: Optional[Dict[str, Any]] = None,
) -> PlanResult:
    """Plans grasps on a depth image.

    depth: 2-D array (height, width), uint16 in units of depth_scale or float32 in metres
    (0 or NaN invalid); any strides. camera: a dict like camera.json. object: a dict like
    object.json. hand_pose: {"translation", "rotation_quat_wxyz"} in the world frame (default:
    ecgrasp-plan's). params: a dict like ecgrasp-plan --params. Raises ValueError on bad input,
    with the message ecgrasp-plan prints. The GIL is released while planning.
    """

def read_depth_png(path: str) -> npt.NDArray[np.uint16]:
    """A 16-bit depth PNG as a (height, width) uint16 array."""
