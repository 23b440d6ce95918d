"""Plans on the bundled banana scene, prints the plans, simulates the best one, and draws each
plan's final grasp (its box of hand positions) on the depth image with matplotlib, if it is
installed.

    python3 plan_and_draw.py [picture.png]
"""
import sys

import numpy as np

import ecgrasp


def rotation(quat_wxyz):
    """The rotation matrix of a unit quaternion (w, x, y, z)."""
    w, x, y, z = quat_wxyz
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def to_pixels(points_w, camera):
    """World points (n, 3) as pixels (n, 2) of a camera dict with pose_world_camera."""
    pose = camera["pose_world_camera"]
    p_c = (np.asarray(points_w) - pose["translation"]) @ rotation(pose["rotation_quat_wxyz"])
    return np.stack([camera["fx"] * p_c[:, 0] / p_c[:, 2] + camera["cx"],
                     camera["fy"] * p_c[:, 1] / p_c[:, 2] + camera["cy"]], axis=1)


def box_edges(ece):
    """The 12 edges of an ECE's box, as pairs of world points."""
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    corners = ece["center"] + (signs * ece["half_extents_m"]) @ rotation(
        ece["rotation_quat_wxyz"]).T
    return [(corners[i], corners[j]) for i in range(8) for j in range(i + 1, 8)
            if np.count_nonzero(signs[i] != signs[j]) == 1]


scene = f"{ecgrasp.data_dir()}/scenes/banana/scene.json"
depth, labels, truth = ecgrasp.render(scene)
camera = ecgrasp.scene_camera(scene)
result = ecgrasp.plan(depth, camera, ecgrasp.scene_object(scene))
for i, p in enumerate(result.plans):
    print(f"plan {i}: {p['grasp_kind']:13s} ECEs {p['ece_ids']}  score {p['score']:.2f}")
run = ecgrasp.simulate(scene, result, 0)
print(f"plan 0 in simulation: {run['outcome']} {run['reason']}".rstrip())

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib is not installed: no picture")
    sys.exit(0)
eces = {e["id"]: e for e in result.eces}
colors = {"surface_grasp": "tab:green", "wall_grasp": "tab:blue", "edge_grasp": "tab:red"}
plt.imshow(np.where(depth > 0, depth * camera["depth_scale"], np.nan), cmap="gray")
for p in result.plans:
    for a, b in box_edges(eces[p["ece_ids"][-1]]):
        uv = to_pixels([a, b], camera)
        plt.plot(uv[:, 0], uv[:, 1], color=colors[p["grasp_kind"]], linewidth=0.8)
plt.xlim(0, depth.shape[1])
plt.ylim(depth.shape[0], 0)
plt.title("final grasps: surface green, wall blue, edge red")
plt.axis("off")
picture = sys.argv[1] if len(sys.argv) > 1 else "plans.png"
plt.savefig(picture, dpi=150, bbox_inches="tight")
print(f"wrote {picture}")
