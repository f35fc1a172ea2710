#!/usr/bin/env python3
"""PyBullet's CPU renderer (TinyRenderer) at 300x300 with RGB, depth and segmentation, on a
small tabletop room, for comparison with `cargo bench --bench render`. Needs `pip install pybullet`.

    python3 tools/pybullet_render_fps.py [frames]
"""
import sys
import time

import pybullet as p
import pybullet_data

frames = int(sys.argv[1]) if len(sys.argv) > 1 else 200
p.connect(p.DIRECT)
p.setAdditionalSearchPath(pybullet_data.getDataPath())
p.loadURDF("plane.urdf")
p.loadURDF("table/table.urdf", [1.5, 0, 0])
p.loadURDF("r2d2.urdf", [0, 1.5, 0.5])
p.loadURDF("duck_vhacd.urdf", [1.3, 0.1, 0.7])
p.loadURDF("teddy_vhacd.urdf", [1.6, -0.2, 0.7])
for i in range(12):
    p.loadURDF("cube_small.urdf", [1.2 + 0.1 * (i % 4), -0.3 + 0.2 * (i // 4), 0.7])
for i in range(4):
    p.loadURDF("sphere2.urdf", [2.5, -1.5 + i, 0.5], globalScaling=0.4)
view = p.computeViewMatrix([-0.5, 0, 1.5], [1.5, 0, 0.6], [0, 0, 1])
proj = p.computeProjectionMatrixFOV(90, 1.0, 0.05, 100)
p.getCameraImage(300, 300, view, proj, renderer=p.ER_TINY_RENDERER)
start = time.perf_counter()
for _ in range(frames):
    p.getCameraImage(300, 300, view, proj, renderer=p.ER_TINY_RENDERER)
elapsed = time.perf_counter() - start
print(f"pybullet {p.getAPIVersion()} TinyRenderer 300x300 rgb+depth+segmentation: {frames / elapsed:.1f} frames/s")
