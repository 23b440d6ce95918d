"""ecgrasp.plan from numpy: the CLI's plans.json on the banana frame, errors as ValueError."""
import json
import os
import subprocess
import tempfile

import numpy as np
import pytest

import ecgrasp

APPS = os.environ["ECGRASP_APPS_DIR"]
DATA = os.environ["ECGRASP_DATA_DIR"]


def plan_with_the_cli(frame_dir):
    """ecgrasp-plan's plans.json for a frame folder, and the folder's camera and object dicts."""
    out = tempfile.mkdtemp(prefix="ecgrasp_py_plans_")
    subprocess.run([f"{APPS}/ecgrasp-plan", frame_dir, "--out", f"{out}/plans.json"], check=True,
                   stdout=subprocess.DEVNULL)
    loaded = []
    for path in (f"{out}/plans.json", f"{frame_dir}/camera.json", f"{frame_dir}/object.json"):
        with open(path) as f:
            loaded.append(json.load(f))
    return loaded


@pytest.fixture(scope="module")
def banana():
    """The banana scene rendered by ecgrasp-render and planned by ecgrasp-plan."""
    d = tempfile.mkdtemp(prefix="ecgrasp_py_")
    subprocess.run([f"{APPS}/ecgrasp-render", "--scene", f"{DATA}/scenes/banana/scene.json",
                    "--out", d], check=True, stdout=subprocess.DEVNULL)
    cli, camera, obj = plan_with_the_cli(d)
    return ecgrasp.read_depth_png(f"{d}/depth.png"), camera, obj, cli, d


def cli_robot_base(banana):
    """The robot_base.json ecgrasp-render wrote beside the banana frame."""
    with open(f"{banana[4]}/robot_base.json") as f:
        return json.load(f)


def without_timings(plans_json):
    j = dict(plans_json)
    j.pop("timings_s", None)
    return j


def test_the_cli_plans_come_back(banana):
    depth, camera, obj, cli, _ = banana
    assert depth.dtype == np.uint16 and depth.shape == (camera["height"], camera["width"])
    # The CLI read where the robot stands from the folder's robot_base.json.
    result = ecgrasp.plan(depth, camera, obj, robot_base=cli_robot_base(banana))
    assert "start_pose_check" in result.timings
    assert without_timings(json.loads(result.to_json())) == without_timings(cli)
    assert [p["ece_ids"] for p in result.plans] == [p["ece_ids"] for p in cli["plans"]]
    kinds = {p["grasp_kind"] for p in result.plans}
    assert kinds == {"surface_grasp", "wall_grasp", "edge_grasp"}
    assert len(result.eces) == len(cli["eces"])
    assert result.eces[0]["center"].shape == (3,)
    assert result.timings["perception"] > 0.0


def test_metres_and_slices_give_the_same_plans(banana):
    depth, camera, obj, cli, _ = banana
    base = cli_robot_base(banana)
    metres = np.where(depth > 0, depth * camera["depth_scale"], np.nan).astype(np.float32)
    assert [p["ece_ids"] for p in ecgrasp.plan(metres, camera, obj, robot_base=base).plans] == \
        [p["ece_ids"] for p in cli["plans"]]
    # A non-contiguous view (every other column of a twice-as-wide array).
    wide = np.zeros((depth.shape[0], 2 * depth.shape[1]), dtype=np.uint16)
    wide[:, ::2] = depth
    view = wide[:, ::2]
    assert not view.flags["C_CONTIGUOUS"]
    assert [p["ece_ids"] for p in ecgrasp.plan(view, camera, obj, robot_base=base).plans] == \
        [p["ece_ids"] for p in cli["plans"]]


def test_a_hand_pose_is_the_start(banana):
    depth, camera, obj, cli, _ = banana
    pose = {"translation": cli["hand_pose"]["translation"],
            "rotation_quat_wxyz": cli["hand_pose"]["rotation_quat_wxyz"]}
    assert [p["ece_ids"] for p in ecgrasp.plan(depth, camera, obj, hand_pose=pose).plans] == \
        [p["ece_ids"] for p in cli["plans"]]
    far = {"translation": [9.0, 9.0, 9.0], "rotation_quat_wxyz": [1, 0, 0, 0]}
    assert ecgrasp.plan(depth, camera, obj, hand_pose=far).plans == []


def test_bad_input_raises_value_error_naming_the_problem(banana):
    depth, camera, obj, _, _ = banana
    cases = [
        (depth[0], camera, obj, "2-D"),
        (depth.astype(np.int32), camera, obj, "uint16"),
        (depth[:-1], camera, obj, "but the camera says"),
        (np.zeros_like(depth), camera, obj, "every pixel is invalid"),
        (depth, {**camera, "fx": -1}, obj, r"camera: .*fx must be in"),
        (depth, camera, {**obj, "extents_m": [1, 2]}, "object: extents_m"),
        (depth, "camera.json", obj, "camera: expected a dict"),
    ]
    for d, c, o, message in cases:
        with pytest.raises(ValueError, match=message):
            ecgrasp.plan(d, c, o)
    with pytest.raises(ValueError, match="params: eces.contact_force: unknown parameter"):
        ecgrasp.plan(depth, camera, obj, params={"eces": {"contact_force": 4.0}})
    with pytest.raises(ValueError, match="hand_pose: "):
        ecgrasp.plan(depth, camera, obj, hand_pose={"translation": [0, 0]})
    with pytest.raises(ValueError, match="depth_scale"):
        ecgrasp.plan(depth, camera, obj, depth_scale=-1.0)
    with pytest.raises(ValueError, match="robot_base: translation"):
        ecgrasp.plan(depth, camera, obj, robot_base={"rotation_quat_wxyz": [1, 0, 0, 0]})
    no_pose = {k: v for k, v in camera.items() if k != "pose_world_camera"}
    with pytest.raises(ValueError, match="robot_base: the robot's base is in the world frame"):
        ecgrasp.plan(depth, no_pose, {**obj, "frame": "camera", "center": [0, 0, 1]},
                     robot_base=cli_robot_base(banana))
    with pytest.raises(ValueError, match="urdf: goes with robot_base"):
        ecgrasp.plan(depth, camera, obj, urdf="/nonexistent.urdf")
    with pytest.raises(ValueError, match="nonexistent.urdf"):
        ecgrasp.plan(depth, camera, obj, robot_base=cli_robot_base(banana),
                     urdf="/nonexistent.urdf")
    with pytest.raises(ValueError):
        ecgrasp.read_depth_png("/nonexistent.png")


REAL = os.path.join(DATA, "..", "..", "shared", "real-scenes", "pcl",
                    "table_scene_mug_stereo_textured")


@pytest.mark.skipif(not os.path.isdir(REAL), reason="../shared/real-scenes is not here")
def test_a_real_frame_gives_the_cli_plans():
    cli, camera, obj = plan_with_the_cli(REAL)
    result = ecgrasp.plan(ecgrasp.read_depth_png(f"{REAL}/depth.png"), camera, obj)
    assert without_timings(json.loads(result.to_json())) == without_timings(cli)
    assert result.plans


def test_tuples_and_a_separate_camera_pose_give_the_same_plans(banana):
    depth, camera, obj, cli, _ = banana
    pose = camera["pose_world_camera"]
    intrinsics = (camera["fx"], camera["fy"], camera["cx"], camera["cy"])
    box = (np.array(obj["center"]), obj["rotation_quat_wxyz"], obj["extents_m"])
    result = ecgrasp.plan(depth, intrinsics, box, depth_scale=camera["depth_scale"],
                          camera_pose=pose, robot_base=cli_robot_base(banana))
    assert [p["ece_ids"] for p in result.plans] == [p["ece_ids"] for p in cli["plans"]]
    # camera_pose overrides the dict's pose: a camera 1 m higher sees the table 1 m lower.
    lifted = {"translation": [pose["translation"][0], pose["translation"][1],
                              pose["translation"][2] + 1.0],
              "rotation_quat_wxyz": pose["rotation_quat_wxyz"]}
    moved = ecgrasp.plan(depth, camera, {**obj, "frame": "world",
                                         "center": [obj["center"][0], obj["center"][1],
                                                    obj["center"][2] + 1.0]},
                         camera_pose=lifted)
    assert [p["ece_ids"] for p in moved.plans] == [p["ece_ids"] for p in cli["plans"]]
    assert moved.eces[0]["center"] == pytest.approx(result.eces[0]["center"] + [0, 0, 1.0],
                                                    abs=1e-6)
    for bad, message in [((1.0, 2.0, 3.0), "camera: expected a dict like camera.json or"),
                         ("k.json", "camera: expected a dict")]:
        with pytest.raises(ValueError, match=message):
            ecgrasp.plan(depth, bad, obj)
    with pytest.raises(ValueError, match="object: expected a dict like object.json or"):
        ecgrasp.plan(depth, camera, (obj["center"], obj["rotation_quat_wxyz"]))
    with pytest.raises(ValueError, match="camera_pose: "):
        ecgrasp.plan(depth, camera, obj, camera_pose={"translation": [0, 0, 0]})
