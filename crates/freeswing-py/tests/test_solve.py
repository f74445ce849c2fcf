"""Point solves against the command line's JSON for the same call: the polynomial method, the
numeric solver, a redundant arm's family with witnesses; bad points refused."""

import json

import pytest

import freeswing
from conftest import FIXTURES, cli_json


def plain(d):
    """A dict as its JSON reads back (tuples as lists)."""
    return json.loads(json.dumps(d))


@pytest.mark.parametrize(
    "source, extra, joint, point",
    [
        ("paper-planar", [], 2, [0.41, -1.01]),
        ("paper-planar-limited", [], 2, [1.2, 0.8]),
        ("paper-spatial", [], 4, [1.2, 0.3, 1.0]),
        (str(FIXTURES / "urdf" / "franka_panda" / "panda.urdf"), ["--tip", "panda_hand_tcp"], 4, [0.4, 0.1, 0.5]),
    ],
)
def test_solves_match_the_command_line(source, extra, joint, point):
    tip = extra[1] if extra else None
    arm = freeswing.load(source, tip=tip)
    got = plain(arm.solve(joint, point))
    doc = cli_json("solve", source, *extra, "--failed-joint", str(joint), "--at", ",".join(map(str, point)))
    doc.pop("schema")
    assert got == doc


def test_the_papers_two_stable_configurations():
    found = freeswing.load("paper-planar").solve(2, [0.41, -1.01])
    assert found["method"] == "polyroot" and found["n_stable"] == 2  # design.md
    assert all(len(s["q"]) == 3 for s in found["solutions"])


def test_bad_points():
    arm = freeswing.load("paper-spatial")
    with pytest.raises(ValueError, match="3"):
        arm.solve(4, [1.0, 2.0])
    with pytest.raises(ValueError):
        arm.solve(4, [1.0, float("nan"), 0.0])
    with pytest.raises(ValueError):
        arm.solve(9, [1.0, 0.0, 0.0])
    with pytest.raises(ValueError):
        arm.solve(4, [1.0, 0.0, 0.0], numeric=True, starts=0)
