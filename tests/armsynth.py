"""Forward model for the IK tests: Plug-in Gait markers on a robot's arms.

Joint angles -> Pinocchio forward kinematics of the robot's URDF -> markers placed the
way Plug-in Gait places them: LSHO above the shoulder centre, LELB on the lateral side
of the elbow's hinge axis, LWRA / LWRB either side of the wrist centre along the wrist's
flexion axis (radial / ulnar), LFIN on the hand, and C7, T10, CLAV, STRN on the chest;
then the whole robot is carried around the lab by a moving rigid transform. This uses
only Pinocchio and the URDF (joint placements and axes), not mocaptk's IK code.

The elbow marker sits on the hinge of the arm's equivalent human elbow: where the
upper-arm rotation axis meets the forearm rotation axis (iCub's axes are 15 mm off its
elbow axis; a human elbow has no such offset).
"""

from __future__ import annotations

import numpy as np
from helpers.robots import frames_at


def _axis_world(model, data, jid):
    j = model.joints[jid].extract()
    ax = np.asarray(j.axis) if hasattr(j, "axis") else np.eye(3)["XYZ".index(
        model.joints[jid].shortname()[-1])]
    M = data.oMi[jid]
    return M.translation.copy(), M.rotation @ ax


def _nearest(points, dirs):
    A, b = np.zeros((3, 3)), np.zeros(3)
    for p, d in zip(points, dirs):
        P = np.eye(3) - np.outer(d, d)
        A += P
        b += P @ p
    return np.linalg.solve(A, b)


def _lines_meet(p1, d1, p2, d2):
    """The point of line 1 nearest to line 2 (where they meet, if they do)."""
    n = np.cross(d1, d2)
    if np.linalg.norm(n) < 1e-9:
        return None
    A = np.stack([d1, -d2, n], 1)
    t = np.linalg.solve(A, p2 - p1)
    return p1 + t[0] * d1


def arm_points(robot, m, d, side: str) -> dict:
    """The joint centres of one arm (root axes) after Pinocchio's forward kinematics in
    ``d``: ``shoulder`` (where the three shoulder axes meet), ``elbow`` (where the upper
    arm's rotation axis meets the forearm's), ``wrist`` (where the wrist axes meet),
    ``hand`` (the finger point: the hand frame, or along its ``hand_axis`` from the
    wrist), and the wrist ``bar`` direction."""
    spec = robot.retarget["arms"][side]
    joints = spec["joints"]
    lines = [_axis_world(m, d, m.getJointId(j)) for j in joints]
    S = _nearest([p for p, _ in lines[:3]], [a for _, a in lines[:3]])
    W = _nearest([p for p, _ in lines[4:]], [a for _, a in lines[4:]])
    X = _lines_meet(lines[2][0], lines[2][1], lines[4][0], lines[4][1])
    if X is None:  # straight arm: the two axes coincide; the elbow axis meets them
        X = _lines_meet(lines[2][0], lines[2][1], lines[3][0], lines[3][1])
    frame = d.oMf[m.getFrameId(spec["hand"])]
    hand = frame.translation.copy()
    if spec.get("hand_axis"):  # the finger point on the hand's long axis
        s_ = spec["hand_axis"].strip()
        ax = np.eye(3)["xyz".index(s_[-1])] * (-1.0 if s_[0] == "-" else 1.0)
        hand = W + np.linalg.norm(hand - W) * (frame.rotation @ ax)
    bar_spec = spec["bar"]
    bar = lines[joints.index(bar_spec["axis"])][1] * bar_spec["sign"]
    return {"shoulder": S, "elbow": X, "wrist": W, "hand": hand, "bar": bar}


def robot_markers(robot, q_by_joint: dict, *, arms=("left", "right"), shoulder_offset=0.05,
                  elbow_width=0.07, wrist_width=0.05, noise=0.0, seed=0, lab_motion=True):
    """Markers (T, M, 3) [m] and labels for joint angles ``q_by_joint`` (name -> (T,))."""
    m = robot.pin_model
    d = m.createData()
    T = len(next(iter(q_by_joint.values())))
    rng = np.random.default_rng(seed)
    names = {"left": "L", "right": "R"}
    R_tr = np.zeros((3, 3))  # thorax axes in root axes, from the retarget map's strings
    for col, key in enumerate("xyz"):
        s = robot.retarget["thorax"]["axes"][key]
        R_tr["xyz".index(s[-1]), col] = -1.0 if s[0] == "-" else 1.0
    up, back = R_tr[:, 2], R_tr[:, 1]
    out = {}
    for t in range(T):
        frames_at(m, d, q_by_joint, t)
        S = {}
        for side in ("left", "right"):
            pts = arm_points(robot, m, d, side)
            S[side] = pts["shoulder"]
            if side not in arms:
                continue
            X, W, hand, bar = pts["elbow"], pts["wrist"], pts["hand"], pts["bar"]
            u, f = X - S[side], W - X
            lateral = np.cross(f, u) if side == "left" else np.cross(u, f)
            nl = np.linalg.norm(lateral)
            lateral = lateral / nl if nl > 1e-9 else np.cross(back, u) / np.linalg.norm(
                np.cross(back, u)) * (1 if side == "left" else -1)
            s = names[side]
            out.setdefault(s + "SHO", []).append(S[side] + shoulder_offset * up)
            out.setdefault(s + "ELB", []).append(X + 0.5 * elbow_width * lateral)
            out.setdefault(s + "WRA", []).append(W + 0.5 * wrist_width * bar)
            out.setdefault(s + "WRB", []).append(W - 0.5 * wrist_width * bar)
            out.setdefault(s + "FIN", []).append(hand.copy())
        for s in ("L", "R"):  # both shoulders define the thorax frame
            side = "left" if s == "L" else "right"
            if side not in arms:
                out.setdefault(s + "SHO", []).append(S[side] + shoulder_offset * up)
        mid = 0.5 * (S["left"] + S["right"])
        out.setdefault("C7", []).append(mid + 0.06 * up + 0.05 * back)
        out.setdefault("T10", []).append(mid - 0.17 * up + 0.09 * back)
        out.setdefault("CLAV", []).append(mid + 0.02 * up - 0.06 * back)
        out.setdefault("STRN", []).append(mid - 0.17 * up - 0.09 * back)
    labels = list(out)
    pos = np.stack([np.array(out[k]) for k in labels], axis=1)
    if lab_motion:  # carry the robot around the lab: turn about the vertical, walk
        yaw = 0.8 * np.sin(np.linspace(0, 3, T)) + 0.4
        c, s_ = np.cos(yaw), np.sin(yaw)
        Rl = np.stack([np.stack([c, -s_, 0 * c], -1), np.stack([s_, c, 0 * c], -1),
                       np.stack([0 * c, 0 * c, 1 + 0 * c], -1)], -2)
        shift = np.stack([np.linspace(0, 0.5, T), np.linspace(1, 0.7, T), np.full(T, 1.1)], -1)
        pos = np.einsum("tij,tmj->tmi", Rl, pos) + shift[:, None, :]
    pos = pos + rng.normal(0.0, noise, pos.shape) if noise else pos
    return pos, labels
