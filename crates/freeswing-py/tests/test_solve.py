"""Point solves against the command line's JSON for the same call: the polynomial method, the
numeric solver, a redundant arm's family with witnesses; bad points refused."""

import json

import pytest

import freeswing
from conftest import FIXTURES, cli_json


def plain(d):
    """A dict as its JSON reads back (tuples as lists)."""
    return json.loads(json.dumps(d))


def same(a, b, path="doc"):
    """Equal documents, numbers to 1e-12 relative: the extension and the command line are two
    builds whose homotopy answers differ in the last bits (seen: 4e-16 in one angle of
    paper-spatial's joint 4 solve, each build deterministic run to run); the cause was not
    traced (a libm call inlined differently is the likeliest)."""
    if isinstance(a, dict):
        assert isinstance(b, dict) and a.keys() == b.keys(), path
        for k in a:
            same(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            same(x, y, f"{path}[{i}]")
    elif isinstance(a, float) and not isinstance(a, bool):
        assert isinstance(b, (int, float)) and abs(a - b) <= 1e-12 * max(1.0, abs(a), abs(b)), (path, a, b)
    else:
        assert a == b, (path, a, b)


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
    got = plain(arm.failure(joint).solve(point))
    doc = cli_json("solve", source, *extra, "--failed-joint", str(joint), "--at", ",".join(map(str, point)))
    doc.pop("schema")
    same(got, doc)


def test_the_papers_two_stable_configurations():
    found = freeswing.load("paper-planar").failure(2).solve([0.41, -1.01])
    assert found["method"] == "polyroot" and found["n_stable"] == 2  # docs/conventions.md
    assert all(len(s["q"]) == 3 for s in found["solutions"])


def test_a_square_spatial_arm_is_solved_completely_by_homotopy():
    spatial = freeswing.load("paper-spatial")
    found = spatial.failure(2).solve([1.2, 0.4, 0.9])
    assert found["method"] == "homotopy" and found["complete"] and found["uncertain_paths"] == 0
    assert found["n_all"] == 6 and found["n_stable"] == 2
    numeric = spatial.failure(2).solve([1.2, 0.4, 0.9], numeric=True, starts=2000)
    assert numeric["method"] == "numeric" and not numeric["complete"]
    assert numeric["n_all"] == found["n_all"]


def test_the_interval_search_answers_as_the_command_line_and_as_homotopy():
    spatial = freeswing.load("paper-spatial")
    found = spatial.failure(2).solve([1.2, 0.4, 0.9], intervals=True)
    assert found["method"] == "intervals" and found["complete"] and found["boxes"] > 0
    assert found["paths"] is None
    doc = cli_json("solve", "paper-spatial", "--failed-joint", "2", "--at", "1.2,0.4,0.9", "--intervals")
    doc.pop("schema")
    same(plain(found), doc)
    by_paths = spatial.failure(2).solve([1.2, 0.4, 0.9])
    assert (found["n_all"], found["n_stable"]) == (by_paths["n_all"], by_paths["n_stable"]) == (6, 2)
    with pytest.raises(ValueError, match="two methods"):
        spatial.failure(2).solve([1.2, 0.4, 0.9], intervals=True, numeric=True)


def test_bad_points():
    arm = freeswing.load("paper-spatial")
    with pytest.raises(ValueError, match="3"):
        arm.failure(4).solve([1.0, 2.0])
    with pytest.raises(ValueError):
        arm.failure(4).solve([1.0, float("nan"), 0.0])
    with pytest.raises(ValueError):
        arm.failure(9).solve([1.0, 0.0, 0.0])
    with pytest.raises(ValueError):
        arm.failure(4).solve([1.0, 0.0, 0.0], numeric=True, starts=0)


def test_a_locked_joint_is_solved_mapped_and_traced_as_on_the_command_line():
    """docs/failure-modes.md: a failure locked at a value gives the locked arm's configurations,
    held as on a stop that never lets go (the planar arm's elbow locked straight: links 1 and 2,
    two configurations at (2, 0.5)); its map counts them and its trace is the two circles."""
    locked = freeswing.load("paper-planar").failure(3).with_mode("locked=0")
    got = plain(locked.solve([2.0, 0.5]))
    doc = cli_json("solve", "paper-planar", "--failed-joint", "3", "--failure", "locked=0", "--at", "2,0.5")
    doc.pop("schema")
    same(got, doc)
    assert got["n_all"] == 2 and got["complete"] and got["failure"] == {"mode": "locked", "angle": 0.0}
    assert all(s["rest"] == "locked" for s in got["solutions"])
    m = locked.map(grid=20, counts="all")
    doc_m = cli_json("map", "paper-planar", "--failed-joint", "3", "--failure", "locked=0", "--grid", "20")
    assert doc_m["failure"] == {"mode": "locked", "angle": 0.0}
    assert m.tolist() == doc_m["all_counts"]
    assert set(m.flatten().tolist()) <= {0, 1, 2} and 2 in m
    t = locked.trace()
    assert t["failure"] == {"mode": "locked", "angle": 0.0} and len(t["curves"]) == 2
    with pytest.raises(ValueError, match="does not compute"):
        freeswing.load("paper-planar").failure(3).with_mode("braked").solve([2.0, 0.5])


def test_a_task_study_matches_the_command_line(tmp_path):
    """docs/tasks.md: Arm.task is the library's study, the document freeswing task writes."""
    points = [[0.41, -1.01], [1.5, 1.5], [5.0, 0.0]]
    got = plain(freeswing.load("paper-planar").task(points, rates=[0.1, 0.2, 0.3]))
    f = tmp_path / "targets.txt"
    f.write_text("\n".join(",".join(map(str, p)) for p in points))
    doc = cli_json("task", "paper-planar", "--targets", str(f), "--rates", "0.1,0.2,0.3")
    doc.pop("schema")
    same(got, doc)
    assert got["targets"][0]["joints"][1]["reachable"] == "stable"
    with pytest.raises(ValueError, match="summing to at most 1"):
        freeswing.load("paper-planar").task(points, rates=[0.5, 0.5, 0.5])


def test_base_placement_matches_the_command_line(tmp_path):
    arm = freeswing.load("paper-planar")
    targets = [[4.0, 0.0], [4.5, 0.5]]
    got = plain(arm.place_base(targets, [(0, 0, 0, 0), (3, 0, 0, 0)], rates=[0.1, 0.1, 0.1]))
    t = tmp_path / "targets.txt"
    t.write_text("4,0\n4.5,0.5\n")
    p = tmp_path / "poses.txt"
    p.write_text("0,0,0,0\n3,0,0,0\n")
    doc = cli_json("task", "paper-planar", "--targets", str(t), "--base-poses", str(p), "--rates", "0.1,0.1,0.1")
    doc.pop("schema")
    same(got, doc)
    assert got["best"] == 1 and got["ranking"] == [1, 0]
    with pytest.raises(ValueError, match="base pose"):
        arm.place_base(targets, [(0, 0, 0)])


def test_mesh_targets_are_read_as_the_library_reads_them(tmp_path):
    f = tmp_path / "targets.obj"
    f.write_text("v 1 0.5 1\nv 1.2 0.3 0.9\nv 0.4 1 1.5\nf 1 2 3\n")
    pts = freeswing.read_targets(str(f))
    assert pts == [[1.0, 0.5, 1.0], [1.2, 0.3, 0.9], [0.4, 1.0, 1.5]]
    assert freeswing.read_targets(str(f), max_targets=2) == pts[:2]
    t = freeswing.load("paper-spatial").task(pts, joints=[4])
    assert len(t["targets"]) == 3
    with pytest.raises(ValueError, match="z = 0"):
        freeswing.read_targets(str(f), rows=2)
