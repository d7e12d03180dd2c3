"""Leg joint centres from raw markers (Harrington's hips, Plug-in Gait's chord) against
Vicon's own Plug-in Gait outputs in pycgm_Movement_trial, a known-answer pelvis, and
NAO's legs from the raw markers of three full-body recordings."""

from __future__ import annotations

import warnings

import ezc3d
import numpy as np
import pytest
from conftest import C3D, SAMPLES

from mocaptk.errors import DataError
from mocaptk.ik import joint_angles
from mocaptk.ik.joint_centres import LegMeasures, chord, hip_centres, leg_centres
from mocaptk.io import read_markers
from mocaptk.markers import Markers

BONES = ("LFEP", "RFEP", "LFEO", "RFEO", "LTIO", "RTIO")


@pytest.fixture(scope="module")
def pycgm():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return read_markers(C3D / "pycgm_Movement_trial.c3d")


def test_the_subjects_widths_are_read_from_the_file(pycgm):
    proc = ezc3d.c3d(str(C3D / "pycgm_Movement_trial.c3d"))["parameters"]["PROCESSING"]
    meas = LegMeasures.of(pycgm)
    for i, s in enumerate("LR"):
        assert meas.knee_width[i] == pytest.approx(proc[f"{s}KneeWidth"]["value"][0] / 1000)
        assert meas.ankle_width[i] == pytest.approx(proc[f"{s}AnkleWidth"]["value"][0] / 1000)


def test_the_chord_is_vicons_to_the_micrometre(pycgm):
    """From Vicon's own hip (knee) centre, the chord function with the file's widths
    gives Vicon's knee (ankle) centre."""
    p = {label: pycgm.positions[:, i] for i, label in enumerate(pycgm.labels)}
    meas = LegMeasures.of(pycgm)
    for i, s in enumerate("LR"):
        knee = chord(p[s + "FEP"], p[s + "THI"], p[s + "KNE"],
                     meas.knee_width[i] / 2 + meas.marker_radius)
        ankle = chord(p[s + "FEO"], p[s + "TIB"], p[s + "ANK"],
                      meas.ankle_width[i] / 2 + meas.marker_radius)
        assert np.abs(knee - p[s + "FEO"]).max() < 1e-6
        assert np.abs(ankle - p[s + "TIO"]).max() < 1e-6


def test_harringtons_hips_against_a_known_pelvis_and_against_davis(pycgm):
    # a pelvis 0.25 m wide and 0.15 m deep, turned and moved: the regression in its frame
    rng = np.random.default_rng(0)
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    Q *= np.sign(np.linalg.det(Q))
    t = np.array([0.3, -0.2, 0.9])
    lasi, rasi, psis = (np.array(v) @ Q.T + t for v in ([0, 0, -0.125], [0, 0, 0.125],
                                                          [-0.15, 0, 0]))
    left, right = hip_centres(lasi[None], rasi[None], psis[None])
    x = -0.24 * 0.15 - 0.0099
    y = -0.30 * 0.25 - 0.0109
    z = 0.33 * 0.25 + 0.0073
    assert np.allclose(right[0], np.array([x, y, z]) @ Q.T + t, atol=1e-12)
    assert np.allclose(left[0], np.array([x, y, -z]) @ Q.T + t, atol=1e-12)
    # Vicon's Plug-in Gait places them by Davis (1991): the two regressions differ
    # by about 2 cm
    c = leg_centres({label: pycgm.positions[:, i] for i, label in enumerate(pycgm.labels)},
                    LegMeasures.of(pycgm))
    for s in "LR":
        d = np.linalg.norm(c[s][0] - pycgm.positions[:, pycgm.index(s + "FEP")], axis=1)
        assert 0.005 < np.median(d) < 0.03


def test_nao_legs_from_raw_markers_match_those_from_the_bone_outputs(pycgm):
    keep = [i for i, label in enumerate(pycgm.labels) if label not in BONES]
    raw = Markers(pycgm.positions[:, keep], tuple(pycgm.labels[i] for i in keep), pycgm.rate,
                  provenance=pycgm.provenance)
    a, b = joint_angles(pycgm, "nao"), joint_angles(raw, "nao")
    for j in a.joint_names:
        d = np.degrees(np.abs(a.positions[:, a.joint_names.index(j)]
                              - b.positions[:, b.joint_names.index(j)]))
        if any(k in j for k in ("Hip", "Knee", "Ankle")):
            assert np.median(d) < 6.0, j  # the hips' 2 cm: up to 5 deg of hip pitch
        else:  # the torso frame leans on the hips' midpoint: 2 cm tilt it by 2-3 deg
            assert np.median(d) < 3.0, j


@pytest.mark.parametrize("name", ["cmu_135_02", "hdm05_HDM_bd_05-01_01_120"])
def test_nao_from_the_cmu_set(name):
    m = read_markers(C3D / f"{name}.c3d")
    q = joint_angles(m, "nao")
    legs = [j for j in q.joint_names if any(k in j for k in ("Hip", "Knee", "Ankle"))]
    Q = q.positions[:, [q.joint_names.index(j) for j in legs]]
    assert np.isfinite(Q).mean() > 0.99
    c = leg_centres({label: m.positions[:, i] for i, label in enumerate(m.labels)})
    for s in "LR":
        hip, knee, ankle = c[s]
        thigh = np.nanmedian(np.linalg.norm(knee - hip, axis=1))
        shank = np.nanmedian(np.linalg.norm(ankle - knee, axis=1))
        assert 0.3 < thigh < 0.55 and 0.3 < shank < 0.55  # an adult's legs
        assert np.nanmedian(hip[:, 2]) > np.nanmedian(knee[:, 2]) > np.nanmedian(ankle[:, 2])


def test_a_recording_without_legs_says_what_is_missing():
    m = read_markers(SAMPLES / "wave_figure8.c3d")
    with pytest.raises(DataError, match=r"NAO's angles need the whole body: no leg markers"
                                        r".*lacks .*LASI") as e:
        joint_angles(m, "nao")
    assert "wave_figure8.c3d" in str(e.value)


def test_the_provenance_says_where_the_leg_centres_came_from(pycgm):
    keep = [i for i, label in enumerate(pycgm.labels) if label not in BONES]
    raw = Markers(pycgm.positions[:, keep], tuple(pycgm.labels[i] for i in keep), pycgm.rate,
                  provenance=pycgm.provenance)
    info = [s["ik"] for s in joint_angles(raw, "nao").provenance["stages"] if "ik" in s][0]
    assert info["leg_centres"].startswith("Plug-in Gait raw markers")
    assert "knee widths 144/139 mm" in info["leg_centres"]
    assert "4 of 5 from the recording's PROCESSING" in info["leg_centres"]  # no diameter
    bones = [s["ik"] for s in joint_angles(pycgm, "nao").provenance["stages"] if "ik" in s][0]
    assert bones["leg_centres"].startswith("Plug-in Gait's bone outputs")
