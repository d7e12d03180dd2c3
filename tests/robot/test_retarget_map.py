"""Retarget maps: each robot's kind picks its IK, and a map's keys are checked on load."""

from __future__ import annotations

import shutil

import pytest

from mocaptk.errors import MocaptkError
from mocaptk.resources import data_dir
from mocaptk.robot import load_robot
from mocaptk.robot.retarget_map import validate


def test_the_built_in_robots_declare_their_kind():
    assert [load_robot(r).kind for r in ("icub", "pepper", "nao")] == [
        "arm7", "pepper-like", "nao-like"]


@pytest.mark.parametrize("bad, message", [
    ({"kind": "hexapod"}, "kind must be one of arm7, pepper-like, nao-like"),
    ({"kind": "arm7", "legs": {}}, "a map of kind arm7 has no \\[legs\\]"),
    ({"kind": "arm7", "arms": {"left": {"joints": [], "hnad": "x"}}},
     "\\[arms.left\\] has no 'hnad'; it has: bar, hand, hand_axis, joints"),
    ({"kind": "pepper-like", "arms": {"middle": {}}},
     "\\[arms.middle\\]: the sides are left and right"),
    ({"kind": "nao-like", "head": {"joint": []}}, "\\[head\\] has no 'joint'"),
])
def test_a_map_with_an_unknown_key_is_refused_naming_it(bad, message):
    with pytest.raises(MocaptkError, match=f"trial.toml: {message}"):
        validate(bad, "trial.toml")


def test_a_custom_robot_folder_is_checked_when_loaded(tmp_path):
    folder = tmp_path / "myicub"
    shutil.copytree(data_dir("robots") / "icub", folder)
    toml = folder / "retarget.toml"
    toml.write_text(toml.read_text().replace("[home]", "[hom]"))
    with pytest.raises(MocaptkError,
                       match="retarget.toml: a map of kind arm7 has no \\[hom\\]"):
        load_robot(str(folder))


@pytest.mark.parametrize("text, message", [("[home\n", "not valid TOML"),
                                           (None, "no such robot description file")])
def test_every_toml_is_read_by_one_loader_with_one_error(tmp_path, text, message):
    from mocaptk.errors import ConfigError
    from mocaptk.pipeline import load_config

    folder = tmp_path / "myicub"
    shutil.copytree(data_dir("robots") / "icub", folder)
    if text is None:
        (folder / "limits.toml").unlink()
        target = folder / "limits.toml"
    else:
        target = folder / "retarget.toml"
        target.write_text(text)
    with pytest.raises(ConfigError, match=f"{target.name}: {message}"):
        load_robot(str(folder))
    bad = tmp_path / "bad.toml"
    bad.write_text("[pollard\n")
    with pytest.raises(ConfigError, match="bad.toml: not valid TOML"):
        load_config([bad])
