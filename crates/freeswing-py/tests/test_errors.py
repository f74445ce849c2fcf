"""Bad input raises ValueError with the library's message, never a crash."""

import numpy as np
import pytest

import freeswing
from conftest import FIXTURES


@pytest.fixture(scope="module")
def arm():
    return freeswing.load("paper-spatial")


def test_wrong_shapes(arm):
    for q in [np.zeros(3), np.zeros(5), np.zeros((2, 3)), np.zeros((2, 2, 4)), 1.0]:
        with pytest.raises(ValueError, match="joint values"):
            arm.gravity(q)
    with pytest.raises(ValueError, match="joint values"):
        arm.gravity_gradient(np.zeros(2))


def test_non_finite_values(arm):
    for bad in [np.nan, np.inf, -np.inf]:
        q = np.zeros(4)
        q[2] = bad
        with pytest.raises(ValueError, match="joint 3|finite"):
            arm.gravity(q)
        with pytest.raises(ValueError):
            arm.gravity(np.array([np.zeros(4), q]))
        with pytest.raises(ValueError):
            arm.torque_hessian(q, 2)


def test_unknown_joints(arm):
    for k in [0, 5, 99]:
        with pytest.raises(ValueError, match="joint"):
            arm.torque_hessian(np.zeros(4), k)
    planar = freeswing.load("paper-planar")
    with pytest.raises(ValueError, match="joint"):
        planar.failure(4).map(grid=8)
    with pytest.raises(ValueError, match="counts"):
        planar.failure(2).map(grid=8, counts="some")
    with pytest.raises(ValueError):
        planar.failure(2).map(grid=0)


def test_missing_and_broken_files(tmp_path):
    with pytest.raises(ValueError, match="no-such-arm"):
        freeswing.load("no-such-arm")
    with pytest.raises(ValueError, match="missing.urdf"):
        freeswing.load(tmp_path / "missing.urdf")
    for bad in sorted((FIXTURES / "bad").glob("*.toml")):
        with pytest.raises(ValueError) as e:
            freeswing.load(bad)
        assert str(e.value), bad
    with pytest.raises(ValueError, match="tip"):
        freeswing.load(FIXTURES / "urdf" / "franka_panda" / "panda.urdf", tip="no_such_link")


def test_spatial_arms_have_no_map():
    with pytest.raises(ValueError):
        freeswing.load("paper-spatial").failure(2).map(grid=8)
