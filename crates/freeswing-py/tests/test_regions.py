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
