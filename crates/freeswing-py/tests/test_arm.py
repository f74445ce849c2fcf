"""Loading arms and reading them: the properties match `freeswing info --json`."""

import freeswing
from conftest import FIXTURES, cli_json


def test_embedded_arms_load_and_describe_themselves():
    names = freeswing.embedded_arms()
    assert "paper-planar" in names and "paper-spatial" in names
    arm = freeswing.load("paper-planar")
    assert arm.dof == 3
    assert arm.name == "paper-planar"
    assert "paper-planar" in repr(arm)


def test_properties_match_the_command_line():
    path = FIXTURES / "urdf" / "franka_panda" / "panda.urdf"
    arm = freeswing.load(path, tip="panda_hand_tcp")
    info = cli_json("info", str(path), "--tip", "panda_hand_tcp")
    assert arm.dof == info["dof"] == 7
    assert arm.joint_names == [j["name"] for j in info["joints"]]
    assert [list(l) if l else None for l in arm.limits] == [j["limits"] for j in info["joints"]]
    assert arm.total_mass == info["total_mass"]
    assert arm.reach == info["reach"]
    assert freeswing.__version__


def test_info_is_the_command_lines():
    import json

    for source, tip in [
        ("paper-planar-spring", None),
        ("paper-spatial", None),
        (str(FIXTURES / "urdf" / "franka_panda" / "panda.urdf"), "panda_hand_tcp"),
        (str(FIXTURES / "arms" / "planar-four.toml"), None),
    ]:
        arm = freeswing.load(source, tip=tip)
        args = ["info", source] + (["--tip", tip] if tip else [])
        doc = cli_json(*args)
        doc.pop("schema")
        assert json.loads(json.dumps(arm.info())) == doc, source
