#!/usr/bin/env bash
# `pip install .` from the source tree into a fresh venv (Debian's python3, its numpy), then the
# installed package plans and simulates the bundled banana scene from its own data, outside the
# source and build trees. Exit 77 (skipped) when a venv cannot be made or PyPI, which serves
# scikit-build-core, cannot be reached.
set -euo pipefail
src="$1"
work="$(mktemp -d /tmp/ecgrasp_wheel_XXXXXX)"
trap 'rm -rf "$work"' EXIT
unset PYTHONPATH  # the build tree's package must not shadow the installed one
if ! /usr/bin/python3 -m venv --system-site-packages "$work/venv" >/dev/null 2>&1; then
  echo "skipped: /usr/bin/python3 -m venv failed (python3-venv missing?)"
  exit 77
fi
pip=("$work/venv/bin/python" -m pip --disable-pip-version-check -q)
if ! "${pip[@]}" download --no-deps --timeout 15 --retries 1 -d "$work/probe" \
    "scikit-build-core>=0.8" >/dev/null 2>&1; then
  echo "skipped: PyPI (scikit-build-core) cannot be reached"
  exit 77
fi
# The release preset's compiler and flags (-Werror), so that ccache serves the compiles it made;
# a build folder of its own (not the checkout's build/wheel).
CXX=/usr/bin/c++ "${pip[@]}" install "$src" --config-settings=cmake.define.ECGRASP_WERROR=ON \
  --config-settings=build-dir="$work/build"
cd "$work"
"$work/venv/bin/python" - "$work" <<'PY'
import os
import sys

import ecgrasp

work = sys.argv[1]
assert ecgrasp.__file__.startswith(work), ecgrasp.__file__
urdf = ecgrasp.default_urdf()
assert urdf.startswith(work) and os.path.isfile(urdf), urdf
scene = os.path.join(ecgrasp.data_dir(), "scenes", "banana", "scene.json")
depth, labels, truth = ecgrasp.render(scene)
result = ecgrasp.plan(depth, ecgrasp.scene_camera(scene), ecgrasp.scene_object(scene))
kinds = {p["grasp_kind"] for p in result.plans}
assert kinds == {"surface_grasp", "wall_grasp", "edge_grasp"}, kinds
run = ecgrasp.simulate(scene, result, 0)
assert run["outcome"] == "success", run
print(f"installed wheel: {len(result.plans)} plans, the first {run['outcome']}")
PY
