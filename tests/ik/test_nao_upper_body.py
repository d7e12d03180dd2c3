"""NAO from a recording without leg markers: the arms and head only, the legs standing."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from conftest import C3D, SAMPLES

from mocaptk.errors import DataError
from mocaptk.io import read_markers
from mocaptk.pipeline import retarget
from mocaptk.robot import load_robot

NAO = load_robot("nao")
LEGS = [j for s in ("left", "right") for j in NAO.retarget["legs"][s]["joints"]]


def markers(path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return read_markers(path)


def test_a_recording_without_legs_is_refused_with_the_way_out():
    from mocaptk.ik import joint_angles

    m = markers(SAMPLES / "wave_figure8.c3d")  # Plug-in Gait's upper body
    with pytest.raises(DataError, match="no leg markers.*--upper-body"):
        joint_angles(m, NAO)
    q = joint_angles(m, NAO, upper_body=True)
    for j in LEGS:  # the home pose: standing straight
        assert np.all(q.joint(j) == 0.0)
    moved = [np.nanmax(q.joint(j)) - np.nanmin(q.joint(j)) for j in ("LShoulderPitch", "RShoulderPitch")]
    assert max(moved) > 0.5   # the arms follow the person


def test_upper_body_arms_match_the_person_by_forward_kinematics():
    # pycgm has both the thorax and the legs: the upper-body arms are checked against
    # the person's segments through NAO's forward kinematics (the pose error)
    res = retarget(markers(C3D / "pycgm_Movement_trial.c3d"), NAO,
                   config={"ik": {"upper_body": True}})
    seg = res.fidelity["segments"]
    assert not any("thigh" in k or "shank" in k for k in seg)
    for k in ("left_upper_arm", "right_upper_arm", "left_forearm", "right_forearm"):
        assert seg[k]["ik"]["median_deg"] < 1.0, k
    assert res.fidelity["balance"]["support_share"]["both"] == 1.0
    for j in LEGS:  # held, unless the balance had to move them
        assert np.abs(res.final.joint(j)).max() < np.radians(5.0)
