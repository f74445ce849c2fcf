"""The voxel workspace and the report against the command line's JSON, report parts merged,
and the report's parts run on a Dask LocalCluster of two workers."""

import importlib.util

import numpy as np
import pytest

import freeswing
from conftest import ROOT, cli_json

COARSE = {"resolution": 0.3, "samples": 20000, "rounds": 3}


def rle_decode(pairs):
    return np.concatenate([np.full(n, v, dtype=np.uint8) for v, n in pairs])


def test_a_locked_joint_workspace_matches_the_command_line():
    """docs/failure-modes.md: the planar arm's joint 3 locked straight leaves the 8 pi annulus;
    the Python call and ``--failure locked=0`` give the same document."""
    locked = freeswing.load("paper-planar").failure(3).with_mode("locked=0")
    assert locked.mode == "locked=0" and locked.lock_values is None
    w = locked.workspace(resolution=0.05)
    doc = cli_json(
        "workspace", "paper-planar", "--failed-joint", "3", "--resolution", "0.05",
        "--failure", "locked=0",
    )
    assert w["failure"] == doc["failure"] == {"mode": "locked", "angle": 0.0}
    for key in ["stable", "reachable", "healthy"]:
        assert w[key] == doc[key], key
    assert abs(w["stable"]["estimate"] - 8 * np.pi) <= w["stable"]["error"] + 0.08 * np.pi
    sweep = freeswing.load("paper-planar-limited").failure(3).with_mode(
        "locked", lock_values=3).workspace(resolution=0.1)
    assert sweep["failure"] == {"mode": "locked", "values": 3}
    with pytest.raises(ValueError, match="goes with"):
        freeswing.load("paper-planar").failure(3).with_mode("locked=0", lock_values=3)
    with pytest.raises(ValueError, match="cannot be locked"):
        freeswing.load("paper-planar-limited").failure(3).with_mode("locked=3")


def test_a_braked_joint_reaches_what_the_healthy_arm_does_on_the_planar_arm():
    """docs/failure-modes.md: gravity brings the planar arm's elbow to rest at every angle, so
    braked it reaches the healthy workspace (the same document as ``--failure braked``)."""
    braked = freeswing.load("paper-planar").failure(2).with_mode("braked", lock_values=12)
    w = braked.workspace(resolution=0.1)
    doc = cli_json(
        "workspace", "paper-planar", "--failed-joint", "2", "--resolution", "0.1",
        "--failure", "braked", "--lock-values", "12",
    )
    assert w["failure"] == doc["failure"] == {"mode": "braked", "values": 12}
    assert w["reachable"] == doc["reachable"]
    assert w["reachable"]["estimate"] >= 0.97 * w["healthy"]["estimate"]


def test_workspace_matches_the_command_line():
    arm = freeswing.load("paper-spatial")
    w = arm.failure(4).workspace(**COARSE)
    doc = cli_json(
        "workspace", "paper-spatial", "--failed-joint", "4", "--resolution", "0.3",
        "--samples", "20000", "--rounds", "3",
    )
    for key in ["arm", "fingerprint", "failed_joint", "torque_bound", "unit", "grid", "healthy",
                "stable", "held", "reachable", "neutral_only", "unstable_only", "retained",
                "samples", "rounds", "seed", "ignore_limits"]:
        assert w[key] == doc[key], key
    nx, ny, nz = doc["grid"]["dims"]
    for fill in ["failed_fill", "healthy_fill"]:
        labels = w[fill]["labels"]
        assert labels.shape == (nz, ny, nx) and labels.dtype == np.uint8
        assert np.array_equal(labels.ravel(), rle_decode(doc[fill]["labels_rle"]))
        assert w[fill]["rounds"] == doc[fill]["rounds"]
        assert w[fill]["converged"] == doc[fill]["converged"]
    # A planar arm: an area on a (ny, nx) grid.
    planar = freeswing.load("paper-planar").failure(2).workspace(resolution=0.1)
    assert planar["unit"] == "m^2" and planar["failed_fill"]["labels"].ndim == 2
    with pytest.raises(ValueError, match="rounds"):
        arm.failure(4).workspace(rounds=0)
    with pytest.raises(ValueError):
        arm.failure(4).workspace(resolution=-1.0)


def test_report_parts_merge_into_the_report_and_match_the_command_line():
    arm = freeswing.load("paper-spatial")
    whole = arm.report(resolution=0.5)
    parts = [arm.report_part(i, 3, resolution=0.5) for i in (3, 1, 2)]
    assert freeswing.merge(parts) == whole
    doc = cli_json("report", "paper-spatial", "--resolution", "0.5")
    doc.pop("schema")
    # One document: the library's, as the command line writes it.
    assert whole == doc
    with pytest.raises(ValueError, match="2 of 3"):
        freeswing.merge(parts[:2])
    other = arm.report_part(2, 3, resolution=0.6)
    with pytest.raises(ValueError, match="other options"):
        freeswing.merge([parts[1], other, parts[0]])


def test_the_dask_example_merges_into_the_single_process_report():
    pytest.importorskip("dask.distributed")
    from dask.distributed import Client, LocalCluster

    spec = importlib.util.spec_from_file_location(
        "dask_report", ROOT / "examples" / "python" / "dask_report.py"
    )
    example = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(example)
    with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster:
        with Client(cluster) as client:
            merged = example.report_on(client, "paper-spatial", None, 4, resolution=0.5)
    assert merged == freeswing.load("paper-spatial").report(resolution=0.5)


def test_a_failure_mirrors_the_library_and_its_workspace_parts_merge():
    arm = freeswing.load("paper-planar-limited")
    failure = arm.failure(2)
    assert (failure.joint, failure.torque_bound, failure.ignore_limits) == (2, 0.0, False)
    partial = failure.with_torque_bound(3.0)
    assert partial.torque_bound == 3.0 and partial.joint == 2
    assert arm.failure(2, ignore_limits=True).ignore_limits
    with pytest.raises(ValueError):
        arm.failure(4)
    with pytest.raises(ValueError):
        failure.with_torque_bound(-1.0)
    options = {"resolution": 0.1, "samples": 5000, "rounds": 2}
    whole = failure.workspace(**options)
    parts = [failure.workspace_part(i, 3, **options) for i in (2, 3, 1)]
    assert [p["part"] for p in parts] == [[2, 3], [3, 3], [1, 3]]
    merged = failure.merge_workspace(parts, **options)
    for key in ["stable", "held", "reachable", "retained", "neutral_only", "unstable_only"]:
        assert merged[key] == whole[key], key
    assert np.array_equal(merged["failed_fill"]["labels"], whole["failed_fill"]["labels"])
    # Parts of another failure, or options, or a part missing, are refused.
    with pytest.raises(ValueError, match="missing"):
        failure.merge_workspace(parts[:2], **options)
    with pytest.raises(ValueError, match="other options"):
        failure.merge_workspace(parts, resolution=0.1, samples=5000, rounds=2, seed=2)
    with pytest.raises(ValueError, match="torque bound"):
        partial.merge_workspace(parts, **options)
    with pytest.raises(ValueError, match="not a workspace part"):
        failure.merge_workspace([{"part": [1, 1]}], **options)


def test_a_report_with_locked_and_braked_rows_matches_the_command_line():
    arm = freeswing.load("paper-planar")
    r = arm.report(resolution=0.2, locked=3, braked=3)
    doc = cli_json("report", "paper-planar", "--resolution", "0.2", "--failure", "free,locked,braked", "--lock-values", "3")
    doc.pop("schema")
    assert r == doc
    assert r["modes"] == {"locked": 3, "braked": 3}
    assert all("locked" in j and "braked" in j for j in r["joints"])
    parts = [arm.report_part(i, 2, resolution=0.2, locked=3, braked=3) for i in (2, 1)]
    assert freeswing.merge(parts) == r
