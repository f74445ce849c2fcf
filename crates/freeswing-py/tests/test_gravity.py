"""Gravity torques, their gradient and the torque Hessian against Pinocchio 4.1.0
(fixtures/reference/urdf-gravity.json, a copy of ../shared/reference/urdf-gravity.json), single
and batched, and against finite differences."""

import json

import numpy as np
import pytest

import freeswing
from conftest import FIXTURES

REFERENCE = json.loads((FIXTURES / "reference" / "urdf-gravity.json").read_text())
TIPS = {
    "franka_panda": "panda_hand_tcp",
    "kuka_iiwa": None,
    "ur5": "tool0",
    "kinova": "j2s6s200_end_effector",
}


def close(ours, theirs, rel, abs_):
    return np.all(np.abs(ours - theirs) <= np.maximum(abs_, rel * np.abs(theirs)))


@pytest.mark.parametrize("key", sorted(TIPS))
def test_matches_pinocchio(key):
    robot = REFERENCE["robots"][key]
    path = FIXTURES / "reference" / robot["urdf"]
    names = robot["joint_names"]
    probe = freeswing.load(path, tip=TIPS[key])
    chain_names = probe.joint_names
    idx = [names.index(n) for n in chain_names]
    hessian_err = robot["error_levels"]["hessian_fd_error_est"]
    batch, expected = [], []
    for config in robot["configs"]:
        theta = config["theta"]
        branch = {n: v for n, v in zip(names, theta) if n not in chain_names}
        arm = freeswing.load(path, tip=TIPS[key], branch_q=branch)
        q = np.array([theta[i] for i in idx])
        g_ref = np.array([config["g"][i] for i in idx])
        dg_ref = np.array([[config["dg_dq"][i][j] for j in idx] for i in idx])
        g = arm.gravity(q)
        assert g.shape == (arm.dof,)
        assert close(g, g_ref, 1e-9, 1e-12), (g, g_ref)
        assert close(arm.gravity_gradient(q), dg_ref, 1e-9, 1e-12)
        for k, ik in enumerate(idx):
            h_ref = np.array([[config["hessian"][ik][j][m] for m in idx] for j in idx])
            h = arm.torque_hessian(q, k + 1)
            assert close(h, h_ref, 1e-7, 10 * hessian_err + 1e-9)
        if not branch:
            batch.append(q)
            expected.append(g_ref)
    if batch:
        # The batch form gives the same torques, row by row.
        g = probe.gravity(np.array(batch))
        assert g.shape == (len(batch), probe.dof)
        assert close(g, np.array(expected), 1e-9, 1e-12)


def test_batches_agree_with_single_calls_and_derivatives_with_differences():
    arm = freeswing.load("paper-spatial")
    rng = np.random.default_rng(7)
    qs = rng.uniform(-np.pi, np.pi, size=(50, arm.dof))
    g = arm.gravity(qs)
    assert np.array_equal(g, np.array([arm.gravity(q) for q in qs]))
    grads = arm.gravity_gradient(qs)
    assert grads.shape == (50, arm.dof, arm.dof)
    h = 1e-6
    for q, grad in zip(qs[:5], grads[:5]):
        for j in range(arm.dof):
            dq = np.zeros(arm.dof)
            dq[j] = h
            fd = (arm.gravity(q + dq) - arm.gravity(q - dq)) / (2 * h)
            assert np.allclose(grad[:, j], fd, atol=1e-6)
        for k in range(1, arm.dof + 1):
            hess = arm.torque_hessian(q, k)
            assert np.allclose(hess, hess.T, atol=1e-12)
            for j in range(arm.dof):
                dq = np.zeros(arm.dof)
                dq[j] = h
                fd = (arm.gravity_gradient(q + dq)[k - 1] - arm.gravity_gradient(q - dq)[k - 1]) / (2 * h)
                assert np.allclose(hess[:, j], fd, atol=1e-5)
    # Lists and integer arrays are taken too.
    assert np.array_equal(arm.gravity([0, 0, 0, 0]), arm.gravity(np.zeros(4)))
    assert arm.gravity(np.zeros((0, arm.dof))).shape == (0, arm.dof)
