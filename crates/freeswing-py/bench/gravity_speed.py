"""Speed of the Python gravity calls on a 7-joint arm (the Panda): one configuration per call
(Python overhead included) and the batch form. A timed script for docs/performance.md, not a
test. Run from the repository root: python crates/freeswing-py/bench/gravity_speed.py"""

import pathlib
import timeit

import numpy as np

import freeswing

ROOT = pathlib.Path(__file__).resolve().parents[3]
arm = freeswing.load(ROOT / "fixtures/urdf/franka_panda/panda.urdf", tip="panda_hand_tcp")
rng = np.random.default_rng(1)
q = rng.uniform(-1, 1, size=arm.dof)
calls = 200_000
best = min(timeit.repeat(lambda: arm.gravity(q), number=calls, repeat=5)) / calls
print(f"arm.gravity(q), one (7,) array per call: {best * 1e6:.3f} us per call (best of 5 x {calls})")
for n in (100_000, 1_000_000, 4_000_000):
    qs = rng.uniform(-1, 1, size=(n, arm.dof))
    t = min(timeit.repeat(lambda: arm.gravity(qs), number=1, repeat=5))
    print(f"arm.gravity(qs), qs of shape ({n}, 7): {t * 1e3:.1f} ms, {n / t / 1e6:.2f} million configurations/s")
