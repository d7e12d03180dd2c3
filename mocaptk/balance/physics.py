"""Does the robot stay standing when it plays a trajectory? A physics check in MuJoCo.

The robot's URDF is loaded into MuJoCo (``MjSpec``) with a free-flying root over a floor,
a collision box under each sole (the support rectangles of ``[balance]``; the soles touch
the floor, not each other), and one position servo per joint, with the gain, joint
damping, armature and friction loss of one of two servo models in ``[physics]`` of the
robot's ``retarget.toml``: ``stiff`` (a servo that holds its set-point within 0.1 deg up
to the joint's torque limit, as Webots' NAO does) or ``compliant`` (the soft servos HULKs
identified on NAO V6). The torque limits are the URDF's ``effort`` (MuJoCo reads them as
the joints' actuator force range). ``damping = "motor"`` gives each joint its motor's
line instead: the effort at rest and none at the no-load speed (the ``no_load`` velocity
profile), a damping of effort / no-load speed (0.16 N m s for NAO's shoulder pitch, 0.47
for its knee). With both models' 1.084 N m s a shoulder's 1.33 N m drive it at about
70 deg/s at most, a fifth of its nominal speed: the variant tells a fall from a speed
the servo model cannot drive from one the robot's own motors could. The robot starts in the
trajectory's first pose with its supporting sole flat on the floor, holds that pose for
``settle`` seconds, plays the trajectory at its own timing (each servo's set-point
interpolated between the samples), and holds the last pose for ``settle`` seconds.

It *fell* when the sole nearer the floor (the one it stands on) tilts more than
``fall_tilt_deg`` from flat, so that the robot is tipping over that foot's edge, or when
the torso drops below ``fall_height`` of its starting height (lying on the floor: a
crouch lowers it too, so that bound is low). Only the soles collide, so
a fall is detected by the feet and the torso, not by the body hitting the floor.

MuJoCo is an optional extra (``pip install 'mocaptk[physics]'``).
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass

import numpy as np

from ..errors import ConfigError, MocaptkError

SETTLE = 1.0  # [s] the first pose held before, the last one after the trajectory
LAG_DEG = 5.0  # [deg] a servo this far behind its set-point is named in the summary
LAG_WINDOW = 2.0  # [s] before a fall, where the servo furthest behind is looked for
FLAT_DEG = 2.0    # [deg] (the standing sole still this flat: the fall has not begun)
SERVOS = ("stiff", "compliant")
DEFAULTS = {"timestep": 0.002, "friction": 1.0, "fall_tilt_deg": 30.0, "fall_height": 0.35,
            "stiff": {"kp": 2000.0, "damping": 1.084, "armature": 0.045, "frictionloss": 0.03},
            "compliant": {"kp": 21.1, "damping": 1.084, "armature": 0.045,
                          "frictionloss": 0.03}}


@dataclass(frozen=True)
class PhysicsResult:
    """What the simulation shows.

    Attributes:
        fell: It tipped over or dropped (see the module's docstring).
        cause: ``"tipped"`` or ``"dropped"`` (None: it stood).
        fall_time: [s] on the trajectory's clock when it fell (None: it stood); negative
            while it was still holding the first pose.
        fall_source_time: [s] the capture's time of the sample playing then (None: not a
            capture sample, e.g. a move from the home pose).
        max_tilt_deg: The largest tilt from flat of the sole it stood on (the lower one)
            before it fell, or over the whole run: how far it rocked onto a foot's edge.
        min_height_ratio: The torso's lowest height over its starting height (likewise).
        tracking_rms_deg: RMS over joints and time of the servos' error from the
            set-points, up to the fall.
        lag_deg: The largest error of one servo from its set-point over the
            ``LAG_WINDOW`` before the robot began to tip (its standing sole last within
            ``FLAT_DEG`` of flat, or the fall itself if it never was in the
            ``LAG_WINDOW`` before; else the whole run): where
            a servo saturates (a pose held or a speed asked beyond its torque: the
            torque limit and the joint damping of the servo model cap its speed at
            about effort / damping), it falls behind.
        lag_joint: That servo's joint.
        lag_time: [s] on the trajectory's clock when it lagged most.
        lag_source_time: [s] the capture's time then (None: not a capture sample).
        simulated_s: Simulated time [s], the holds included.
        seconds: Wall-clock time of the simulation [s].
    """

    fell: bool
    cause: str | None
    fall_time: float | None
    fall_source_time: float | None
    max_tilt_deg: float
    min_height_ratio: float
    tracking_rms_deg: float
    simulated_s: float
    seconds: float
    lag_deg: float = 0.0
    lag_joint: str | None = None
    lag_time: float | None = None
    lag_source_time: float | None = None

    def as_dict(self) -> dict:
        return asdict(self)

    def summary(self) -> str:
        """One line for a user."""
        if not self.fell:
            return (f"stood through {self.simulated_s:.1f} s (the standing foot tilted at "
                    f"most {self.max_tilt_deg:.1f} deg){self._lag()}")
        at = f"{self.fall_time:.2f} s"
        if self.fall_source_time is not None:
            at += f" (capture time {self.fall_source_time:.2f} s)"
        elif self.fall_time is not None and self.fall_time < 0:
            at += " (holding the first pose)"
        if self.cause == "tipped":
            how = f"tipped over the edge of its standing foot ({self.max_tilt_deg:.0f} deg)"
        else:
            how = f"its torso dropped to {100 * self.min_height_ratio:.0f} % of its height"
        return f"fell at {at}: {how}{self._lag()}"

    def _lag(self) -> str:
        """The servo furthest behind, where one fell LAG_DEG or more behind."""
        if self.lag_joint is None or self.lag_deg < LAG_DEG:
            return ""
        at = f"{self.lag_time:.2f} s"
        if self.lag_source_time is not None:
            at += f" (capture time {self.lag_source_time:.2f} s)"
        elif self.lag_time is not None and self.lag_time < 0:
            at += " (holding the first pose)"
        return (f"; the servo furthest behind its set-point: {self.lag_joint} by "
                f"{self.lag_deg:.0f} deg at {at}")


def parameters(robot, servo: str = "stiff") -> dict:
    """The simulation's parameters, flat: :data:`DEFAULTS` updated by the robot's
    ``[physics]``, with the ``servo`` model's gain, damping, armature and friction loss."""
    if servo not in SERVOS:
        raise ConfigError(f"the servo model is one of {', '.join(SERVOS)}, not {servo!r}")
    table = dict(robot.retarget.get("physics") or {})
    out = {k: v for k, v in (DEFAULTS | table).items() if k not in SERVOS}
    return out | DEFAULTS[servo] | dict(table.get(servo) or {})


def _mujoco():
    try:
        import mujoco
    except ImportError as exc:
        raise MocaptkError("the physics check needs MuJoCo: pip install "
                           "'mocaptk[physics]' (or pip install mujoco)") from exc
    return mujoco


def _set(obj, name: str, value: float) -> None:
    """A joint attribute that is a scalar in some MuJoCo releases and a vector in others."""
    try:
        setattr(obj, name, value)
    except TypeError:
        setattr(obj, name, [value] + [0.0] * (len(getattr(obj, name)) - 1))


def build_model(robot, params: dict | None = None):
    """(the compiled ``MjModel``, its actuated joints' names in actuator order)."""
    mujoco = _mujoco()
    p = parameters(robot) if params is None else params
    bal = robot.retarget.get("balance")
    if not bal:
        raise MocaptkError(f"robot {robot.name!r} has no [balance] table in its "
                           "retarget.toml: the physics check needs its soles")
    spec = mujoco.MjSpec.from_file(str(robot.urdf))
    spec.option.timestep = float(p["timestep"])
    root = spec.worldbody.first_body()
    root.add_freejoint()
    root.add_site(name="mocaptk_root")
    friction = [float(p["friction"]), 0.005, 0.0001]
    spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[10, 10, 0.1],
                            friction=friction)
    for side in ("left", "right"):
        body = spec.body(bal["soles"][side])
        (x0, x1), (y0, y1) = bal[f"{side}_polygon"]["x"], bal[f"{side}_polygon"]["y"]
        # contype 2, conaffinity 1: a sole touches the floor (1, 1), not the other sole
        body.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[(x1 - x0) / 2, (y1 - y0) / 2, 0.002],
                      pos=[(x1 + x0) / 2, (y1 + y0) / 2, 0.002], mass=0.0, friction=friction,
                      contype=2, conaffinity=1)
        body.add_site(name=f"mocaptk_sole_{side}")
    names = []
    motor = p["damping"] == "motor"
    if isinstance(p["damping"], str) and not motor:
        raise ConfigError(f"[physics] damping is a number [N m s] or \"motor\", not "
                          f"{p['damping']!r}")
    if motor:  # each joint's motor line: its effort at rest, none at its no-load speed
        try:
            lim = robot.limits(velocity="no_load")
        except MocaptkError as exc:
            raise ConfigError(f"[physics] damping = \"motor\" needs robot {robot.name!r}'s "
                              f"no_load velocity profile: {exc}") from exc
        no_load = dict(zip(lim.joint_names, lim.velocity))
    for j in spec.joints:
        if j.type != mujoco.mjtJoint.mjJNT_HINGE:
            continue
        if motor:
            effort, speed = float(j.actfrcrange[1]), no_load.get(j.name, np.nan)
            if not (effort > 0 and np.isfinite(speed) and speed > 0):
                raise ConfigError(f"[physics] damping = \"motor\": joint {j.name!r} of "
                                  f"robot {robot.name!r} has no effort or no no-load speed")
            damping = effort / speed
        else:
            damping = float(p["damping"])
        _set(j, "damping", damping)
        _set(j, "armature", float(p["armature"]))
        _set(j, "frictionloss", float(p["frictionloss"]))
        a = spec.add_actuator(name=j.name, target=j.name, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        a.set_to_position(kp=float(p["kp"]))  # its torque: the joint's force range
        names.append(j.name)
    return spec.compile(), names


def set_points(traj, robot, names: list[str], times: np.ndarray) -> np.ndarray:
    """The servos' set-points (len(times), len(names)) at ``times`` on the trajectory's
    clock: each joint interpolated between the samples (held before the first and after
    the last); a joint the trajectory lacks copies the one it is tied to, else holds 0."""
    col = {n: i for i, n in enumerate(traj.joint_names)}
    tied = robot.retarget.get("tied") or {}
    out = np.zeros((len(times), len(names)))
    for k, n in enumerate(names):
        src = n if n in col else tied.get(n)
        if src in col:
            out[:, k] = np.interp(times, traj.time, traj.positions[:, col[src]])
    return out


def simulate(traj, robot, *, settle: float = SETTLE, servo: str = "stiff",
             params: dict | None = None) -> PhysicsResult:
    """Play ``traj`` on ``robot`` in MuJoCo with the ``servo`` model (``params``
    overrides single values, e.g. ``{"kp": 400}``); see the module's docstring."""
    mujoco = _mujoco()
    p = parameters(robot, servo) | (params or {})
    model, names = build_model(robot, p)
    data = mujoco.MjData(model)
    dt = model.opt.timestep
    t0, t1 = float(traj.time[0]), float(traj.time[-1])
    times = t0 - settle + dt * np.arange(int(round((t1 - t0 + 2 * settle) / dt)))
    ctrl = set_points(traj, robot, names, times)
    qadr = np.array([model.joint(n).qposadr[0] for n in names])
    _place(mujoco, model, data, qadr, ctrl[0], _first_support(traj))
    root = model.site("mocaptk_root").id
    soles = [model.site(f"mocaptk_sole_{s}").id for s in ("left", "right")]
    h0 = float(data.site_xpos[root][2])
    fell_at, cause, tilt_max, h_min, sq, n = None, None, 0.0, 1.0, 0.0, 0
    worst, worst_j = np.zeros(len(times)), np.zeros(len(times), dtype=np.int64)
    tilts = np.zeros(len(times))
    start = time.perf_counter()
    for k in range(len(times)):
        data.ctrl[:] = ctrl[k]
        mujoco.mj_step(model, data)
        low = soles[0] if data.site_xpos[soles[0]][2] <= data.site_xpos[soles[1]][2] \
            else soles[1]
        z = data.site_xmat[low][8]  # the standing sole's normal against the vertical
        tilt = float(np.degrees(np.arccos(min(1.0, max(-1.0, z)))))
        h = float(data.site_xpos[root][2]) / h0
        tilt_max, h_min = max(tilt_max, tilt), min(h_min, h)
        tilts[k] = tilt
        err = data.qpos[qadr] - ctrl[k]
        sq, n = sq + float(err @ err), n + len(err)
        worst_j[k] = j = int(np.argmax(np.abs(err)))
        worst[k] = abs(err[j])
        if tilt > p["fall_tilt_deg"] or h < p["fall_height"]:
            fell_at, cause = float(times[k]), "tipped" if tilt > p["fall_tilt_deg"] else "dropped"
            break
    seconds = time.perf_counter() - start

    def capture_time(t):
        if traj.source_time is None or not t0 <= t <= t1:
            return None
        s = float(np.interp(t, traj.time, traj.source_time))
        return s if np.isfinite(s) else None

    source = capture_time(fell_at) if fell_at is not None else None
    # the servo furthest behind: over the LAG_WINDOW before the robot began to tip (its
    # standing sole last flat within FLAT_DEG, no earlier than LAG_WINDOW before the fall:
    # the servos lag behind a falling body as it goes), else over the whole run
    last, first = len(times), 0
    if fell_at is not None:
        window = int(round(LAG_WINDOW / dt))
        last = k + 1
        flat = np.flatnonzero(tilts[max(0, last - window):last] < FLAT_DEG)
        last = max(0, last - window) + int(flat[-1]) + 1 if flat.size else last
        first = max(0, last - window)
    lag_k = first + int(np.argmax(worst[first:last])) if last > first else 0
    return PhysicsResult(
        fell=fell_at is not None, cause=cause, fall_time=None if fell_at is None else fell_at - t0,
        fall_source_time=source, max_tilt_deg=tilt_max, min_height_ratio=h_min,
        tracking_rms_deg=float(np.degrees(np.sqrt(sq / max(n, 1)))),
        simulated_s=float(len(times) * dt), seconds=seconds,
        lag_deg=float(np.degrees(worst[lag_k])), lag_joint=names[int(worst_j[lag_k])],
        lag_time=float(times[lag_k]) - t0, lag_source_time=capture_time(float(times[lag_k])))


def _first_support(traj) -> str:
    """The sole that starts flat on the floor: the first sample's supporting one."""
    f = traj.flags or {}
    if "support_left" in f and "support_right" in f and not f["support_left"][0] \
            and f["support_right"][0]:
        return "right"
    return "left"


def _place(mujoco, model, data, qadr, angles, side: str) -> None:
    """Joints at ``angles``, the root turned and lifted so that ``side``'s sole lies flat
    on the floor (0.5 mm above it), at rest."""
    data.qpos[:] = model.qpos0
    data.qpos[qadr] = angles
    data.qpos[3:7] = [1.0, 0.0, 0.0, 0.0]
    mujoco.mj_kinematics(model, data)
    site = model.site(f"mocaptk_sole_{side}").id
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, data.site_xmat[site].reshape(3, 3).T.flatten())
    data.qpos[3:7] = quat  # the root turned by the sole's rotation's inverse
    mujoco.mj_kinematics(model, data)
    data.qpos[:3] -= data.site_xpos[site] - [0.0, 0.0, 0.0005]  # the sole at the origin
    data.qvel[:] = 0.0
    mujoco.mj_forward(model, data)
