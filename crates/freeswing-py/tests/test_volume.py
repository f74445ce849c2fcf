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


def test_workspace_matches_the_command_line():
    arm = freeswing.load("paper-spatial")
    w = arm.workspace(4, **COARSE)
    doc = cli_json(
        "workspace", "paper-spatial", "--failed-joint", "4", "--resolution", "0.3",
        "--samples", "20000", "--rounds", "3",
    )
    for key in ["arm", "failed_joint", "unit", "healthy", "stable", "held", "reachable",
                "neutral_only", "unstable_only", "retained"]:
        assert w[key] == doc[key], key
    for key in ["origin", "resolution", "dims", "planar"]:
        assert list(np.ravel(w["grid"][key])) == list(np.ravel(doc["grid"][key])), key
    nx, ny, nz = doc["grid"]["dims"]
    for fill in ["failed_fill", "healthy_fill"]:
        labels = w[fill]["labels"]
        assert labels.shape == (nz, ny, nx) and labels.dtype == np.uint8
        assert np.array_equal(labels.ravel(), rle_decode(doc[fill]["labels_rle"]))
        assert w[fill]["rounds"] == doc[fill]["rounds"]
        assert w[fill]["converged"] == doc[fill]["converged"]
    # A planar arm: an area on a (ny, nx) grid.
    planar = freeswing.load("paper-planar").workspace(2, resolution=0.1)
    assert planar["unit"] == "m^2" and planar["failed_fill"]["labels"].ndim == 2
    with pytest.raises(ValueError, match="rounds"):
        arm.workspace(4, rounds=0)
    with pytest.raises(ValueError):
        arm.workspace(4, resolution=-1.0)


def test_report_parts_merge_into_the_report_and_match_the_command_line():
    arm = freeswing.load("paper-spatial")
    whole = arm.report(resolution=0.5)
    parts = [arm.report_part(i, 3, resolution=0.5) for i in (3, 1, 2)]
    assert freeswing.merge_report(parts) == whole
    doc = cli_json("report", "paper-spatial", "--resolution", "0.5")
    doc.pop("schema")
    doc["grid"].pop("cells")
    got = dict(whole)
    got["grid"] = {k: list(v) if isinstance(v, (list, tuple)) else v for k, v in got["grid"].items()}
    doc["grid"] = {k: list(v) if isinstance(v, list) else v for k, v in doc["grid"].items()}
    assert got == doc
    with pytest.raises(ValueError, match="2 of 3"):
        freeswing.merge_report(parts[:2])
    other = arm.report_part(2, 3, resolution=0.6)
    with pytest.raises(ValueError, match="other options"):
        freeswing.merge_report([parts[1], other, parts[0]])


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
