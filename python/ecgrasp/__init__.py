"""ecgrasp: grasp planning that exploits environmental constraints (Eppner & Brock 2015).

Plan on a depth image given as a numpy array, render a scene, and execute a plan on the
simulated Barrett WAM + BH-262:

    import ecgrasp
    scene = ecgrasp.data_dir() + "/scenes/banana/scene.json"  # or a dict like scene.json
    depth, labels, truth = ecgrasp.render(scene)
    result = ecgrasp.plan(depth, ecgrasp.scene_camera(scene), ecgrasp.scene_object(scene))
    run = ecgrasp.simulate(scene, result, plan=0)
"""
import os as _os

from ecgrasp._ecgrasp import (
    PlanResult,
    default_urdf,
    plan,
    read_depth_png,
    render,
    scene_camera,
    scene_object,
    simulate,
)


def data_dir() -> str:
    """The bundled data folder (scenes/, urdf/, eces/): installed, share/ecgrasp; in a build
    tree, the source tree's data/."""
    return _os.path.dirname(_os.path.dirname(default_urdf()))


__all__ = [
    "PlanResult",
    "data_dir",
    "default_urdf",
    "plan",
    "read_depth_png",
    "render",
    "scene_camera",
    "scene_object",
    "simulate",
]
