"""ecgrasp.render and ecgrasp.simulate: what ecgrasp-render writes and ecgrasp-sim reports."""
import json
import os
import subprocess
import tempfile

import numpy as np
import pytest

import ecgrasp

APPS = os.environ["ECGRASP_APPS_DIR"]
DATA = os.environ["ECGRASP_DATA_DIR"]
BANANA = os.path.join(DATA, "scenes", "banana", "scene.json")


def load(path):
    with open(path) as f:
        return json.load(f)


@pytest.fixture(scope="module")
def rendered():
    """The banana scene written by ecgrasp-render."""
    d = tempfile.mkdtemp(prefix="ecgrasp_py_render_")
    subprocess.run([f"{APPS}/ecgrasp-render", "--scene", BANANA, "--out", d], check=True,
                   stdout=subprocess.DEVNULL)
    return d


def test_render_gives_what_ecgrasp_render_writes(rendered):
    depth, labels, truth = ecgrasp.render(BANANA)
    assert depth.dtype == np.uint16 and labels.dtype == np.uint16
    assert np.array_equal(depth, ecgrasp.read_depth_png(f"{rendered}/depth.png"))
    assert np.array_equal(labels, ecgrasp.read_depth_png(f"{rendered}/labels.png"))
    assert truth == load(f"{rendered}/ground_truth.json")
    assert ecgrasp.scene_camera(BANANA) == load(f"{rendered}/camera.json")
    assert ecgrasp.scene_object(BANANA) == load(f"{rendered}/object.json")
    # A dict like scene.json renders the same frame; the object is seen.
    depth_of_dict, labels_of_dict, _ = ecgrasp.render(load(BANANA))
    assert np.array_equal(depth_of_dict, depth)
    object_label = next(e["id"] for e in truth["labels"] if e["name"] == "object")
    assert np.count_nonzero(labels_of_dict == object_label) > 100


def test_render_refuses_bad_scenes():
    scene = load(BANANA)
    with pytest.raises(ValueError, match="scene: expected a dict like scene.json or the path"):
        ecgrasp.render(42)
    with pytest.raises(ValueError, match="/nonexistent/scene.json"):
        ecgrasp.render("/nonexistent/scene.json")
    scene["camera"]["width"] = -3
    with pytest.raises(ValueError, match="scene: camera: width and height must be positive"):
        ecgrasp.render(scene)


def test_simulate_reports_what_ecgrasp_sim_reports(rendered):
    depth, _, _ = ecgrasp.render(BANANA)
    result = ecgrasp.plan(depth, ecgrasp.scene_camera(BANANA), ecgrasp.scene_object(BANANA))
    assert result.plans
    out = tempfile.mkdtemp(prefix="ecgrasp_py_sim_")
    with open(f"{out}/plans.json", "w") as f:
        f.write(result.to_json())
    subprocess.run([f"{APPS}/ecgrasp-sim", "--scene", BANANA, "--plans", f"{out}/plans.json",
                    "--plan", "1", "--report", f"{out}/execution.json"], check=True,
                   stdout=subprocess.DEVNULL)
    cli = load(f"{out}/execution.json")["plans"][0]
    run = ecgrasp.simulate(BANANA, result, 0)
    for key in ("wall_s",):
        cli.pop(key)
        run.pop(key)
    assert run == cli
    assert run["outcome"] in ("success", "failure", "unreachable", "collision")
    assert run["modes"], "every run enters at least its first mode"


def test_simulate_refuses_bad_input():
    depth, _, _ = ecgrasp.render(BANANA)
    camera = ecgrasp.scene_camera(BANANA)
    result = ecgrasp.plan(depth, camera, ecgrasp.scene_object(BANANA))
    count = len(result.plans)
    with pytest.raises(ValueError, match=f"plan: {count} is not a plan index"):
        ecgrasp.simulate(BANANA, result, count)
    with pytest.raises(ValueError, match="plan: -1 is not a plan index"):
        ecgrasp.simulate(BANANA, result, -1)
    with pytest.raises(ValueError, match="/nonexistent.urdf"):
        ecgrasp.simulate(BANANA, result, 0, urdf="/nonexistent.urdf")
    with pytest.raises(ValueError, match="physics: "):
        ecgrasp.simulate(BANANA, result, 0, physics={"no_such_field": 1})
    # A hand that starts out of reach finds no plan: nothing to simulate.
    far = {"translation": [9.0, 9.0, 9.0], "rotation_quat_wxyz": [1, 0, 0, 0]}
    none = ecgrasp.plan(depth, camera, ecgrasp.scene_object(BANANA), hand_pose=far)
    with pytest.raises(ValueError, match=r"plan: 0 is not a plan index \(the result has 0 plans\)"):
        ecgrasp.simulate(BANANA, none)


def test_the_readme_quick_start_runs(tmp_path, monkeypatch):
    """The README's Python block (under "## From Python") runs as it is written."""
    with open(os.path.join(DATA, "..", "README.md")) as f:
        readme = f.read()
    section = readme[readme.index("## From Python"):]
    code = section[section.index("```python\n") + len("```python\n"):]
    code = code[:code.index("```")]
    monkeypatch.chdir(tmp_path)
    exec(compile(code, "README.md (From Python)", "exec"), {})
    written = json.loads((tmp_path / "plans.json").read_text())
    assert written["plans"], "the quick start writes the plans it printed"
