"""Traces against the command line's JSON for the same call (all but the run time)."""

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
        ("paper-planar-limited", 2, {"starts": 16}, ["--starts", "16"]),
        ("paper-spatial", 1, {"plane": "z=1", "starts": 16, "aimed": 4},
         ["--plane", "z=1", "--starts", "16", "--aimed", "4"]),
        ("paper-spatial", 4, {"plane": (0.0, 0.0, 1.0, 1.0), "starts": 16, "aimed": 0},
         ["--plane", "0,0,1,1", "--starts", "16", "--aimed", "0"]),
    ],
)
def test_traces_match_the_command_line(name, joint, kwargs, flags):
    got = plain(freeswing.load(name).failure(joint).trace(**kwargs))
    doc = cli_json("trace", name, "--failed-joint", str(joint), *flags)
    for d in (got, doc):
        d.pop("seconds")
    doc.pop("schema")
    assert got == doc
    assert got["curves"], "no curve"


def test_bad_planes():
    arm = freeswing.load("paper-spatial")
    with pytest.raises(ValueError):
        arm.failure(1).trace(plane="w=3")
    with pytest.raises(ValueError):
        arm.failure(1).trace(plane=(0.0, 0.0, 0.0, 1.0))
    with pytest.raises(ValueError):
        arm.failure(1).trace()  # a spatial arm needs a slice
    with pytest.raises(ValueError):
        arm.failure(1).trace(plane="z=1", starts=10**9)
