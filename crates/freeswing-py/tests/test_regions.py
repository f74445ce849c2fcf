"""Regions against the command line's JSON for the same call (all but the run time)."""

import json

import pytest

import freeswing
from conftest import cli_json


def plain(d):
    return json.loads(json.dumps(d))


@pytest.mark.parametrize(
    "name, joint, kwargs, flags",
    [
        ("paper-planar", 2, {}, []),
        ("paper-planar-limited", 3, {"merge_equal": True}, ["--merge-equal"]),
        ("paper-spatial", 1, {"plane": "z=1", "trace_starts": 32, "starts": 64},
         ["--plane", "z=1", "--trace-starts", "32", "--starts", "64"]),
    ],
)
def test_regions_match_the_command_line(name, joint, kwargs, flags):
    got = plain(freeswing.load(name).failure(joint).regions(**kwargs))
    doc = cli_json("regions", name, "--failed-joint", str(joint), *flags)
    for d in (got, doc):
        d.pop("seconds")
    doc.pop("schema")
    assert got == doc
    assert got["regions"]
    assert all(r["area"] > 0 for r in got["regions"])


def test_locate_finds_the_region_holding_a_point():
    failure = freeswing.load("paper-spatial").failure(3)
    r = failure.regions(plane="z=1", with_stability=True)
    for point, stable in [((-1.083, -2.083, 1.0), 6), ((-1.917, -1.417, 1.0), 4),
                          ((-0.083, -1.25, 1.0), 7)]:
        label = freeswing.locate(r, point)
        region = next(g for g in r["regions"] if g["label"] == label)
        assert region["stable"] == stable == failure.solve(list(point))["n_stable"]
    assert freeswing.locate(r, (40.0, 40.0, 1.0)) is None
    with pytest.raises(ValueError, match="off the slice"):
        freeswing.locate(r, (0.0, 0.0, 1.5))
    with pytest.raises(ValueError, match="three coordinates"):
        freeswing.locate(r, (0.0, 0.0))
