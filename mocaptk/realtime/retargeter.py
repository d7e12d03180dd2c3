"""Real-time retargeting: one frame in, one safe robot command out (paper 001's real-time
approach; the off-line pipeline's stages with nothing that looks ahead).

Per frame: the causal gap filler (:class:`~mocaptk.rebuild.CausalFiller`, kept to the
markers the angles use and their rigid donors), the joint angles (the frame-chain IK for
arms, Pepper's and NAO's vector-angle methods; the off-line IK's own compiled kernels,
see :mod:`mocaptk.ik.kernels`; an angle undefined at a singular pose is held from the
last frame), the causal moving average with its state carried, the smooth saturation
into the range (cosine range scaling from the human range table instead, on request),
the forward Pollard filter (starting at rest; velocity- and acceleration-limited), the
position guard, then one ruckig tracking step at the output rate (jerk-limited;
positions clamped outside ruckig, which ignores them). This is ``retarget --preserve
timing`` in its causal form.

Late frames (not newer than the last one accepted), duplicates and frames in which the IK
has no answer leave the target where it was: the robot holds or eases to a stop. The
command is never NaN and never leaves the position, velocity, acceleration or jerk limits.
"""

from __future__ import annotations

import math
import warnings

import numpy as np

from ..adapt.guard import MARGIN, guard_bounds
from ..adapt.kernels import pollard_step
from ..adapt.pollard import KS, limits_mode
from ..adapt.saturate import KNEE, FrameSaturation
from ..adapt.scale import cosine_map, table_ranges
from ..adapt.smooth import MovingAverage
from ..errors import DataError, MocaptkError, MocaptkWarning
from ..ik.arm7 import SINGULAR_DEG
from ..rebuild import CausalFiller
from ..timing.moves import Tracker, home_pose
from .angles import ArmAngles, NaoAngles, PepperAngles


JUMP_S, JUMP_TICKS = 1.0, 50  # an input clock jump past both restarts the command clock
MAX_T = 1e9                   # [s] (32 years): a later time is no capture's clock


class RealtimeRetargeter:
    """Stateful retargeter for one robot and one marker layout.

    Args:
        robot: A :class:`~mocaptk.robot.Robot` with arms in its retarget map (iCub or a
            URDF arm; Plug-in Gait markers), Pepper (MediaPipe landmarks) or NAO
            (MediaPipe world landmarks or full-body Plug-in Gait markers), or its name.
        labels: Marker or landmark labels in the order of the frames given to :meth:`step`.
        rate: Input frame rate [Hz].
        arm: ``"left"``, ``"right"`` or ``"both"``.
        rate_out: Command rate [Hz] (default: the input rate); each input frame yields
            the commands of the output ticks up to its time.
        taps: Moving-average length (paper 001: 4); 1 turns smoothing off.
        ks: Pollard stiffness per frame^2.
        scale: Cosine range scaling from the robot's human-range table (paper 001; off by
            default: it moves the neutral pose and compresses small angles).
        saturate, knee: Bend angles past a limit smoothly onto it (the knee's width
            [rad] inside each end of the guard's bounds), as the off-line pipeline does.
        shoulder_offset, elbow_width: Plug-in Gait measurements [m], as in the off-line IK.
        base, tip: A plain URDF arm: the links it hangs from and ends in (its 7 joints
            between them), driven by the ``arm`` side's markers (``both``: the left).
        space, image_size: The input's space: ``"world"`` (MediaPipe world landmarks,
            metres), ``"image"`` (normalised; ``image_size`` (W, H) in pixels; Pepper),
            ``"pixels"`` (Pepper) or ``"lab"`` (markers; NAO from Plug-in Gait).
        limits: The robot's :class:`~mocaptk.robot.Limits` to respect (default: its
            default profiles).
        pollard, acceleration: The forward Pollard filter on (velocity-limited), and also
            acceleration-limited (the default).
        guard_margin: The position guard's margin inside each end of the range [rad].
        record: Keep every adapted target in :attr:`targets` (tests, off-line checks).

    :meth:`from_config` takes these from a ``mocaptk retarget`` configuration instead.
    """

    def __init__(self, robot, labels, rate: float, *, arm: str = "both",
                 rate_out: float | None = None, taps: int = 4, ks: float = KS,
                 scale: bool = False, saturate: bool = True, knee: float = KNEE,
                 shoulder_offset: float = 0.0, elbow_width: float = 0.0,
                 singular_deg: float = SINGULAR_DEG, filler_options: dict | None = None,
                 space: str = "world", image_size=None, limits=None, pollard: bool = True,
                 acceleration: bool = True, guard_margin: float = MARGIN,
                 base: str | None = None, tip: str | None = None, record: bool = False):
        from ..robot import load_robot

        rob = load_robot(robot) if isinstance(robot, str) else robot
        if rob.kind == "arm7" and not rob.retarget.get("arms"):
            rob, arm = _urdf_arm(rob, base, tip, arm)
        self.robot = rob
        self.labels = tuple(labels)
        self.rate = float(rate)
        self.dt_out = 1.0 / float(rate_out or rate)
        limits = limits if limits is not None else rob.limits()

        if rob.kind == "pepper-like":
            self.angles = PepperAngles(rob, self.labels, limits, self.rate,
                                       singular_deg=singular_deg, space=space,
                                       image_size=image_size)
        elif rob.kind == "nao-like":
            self.angles = NaoAngles(rob, self.labels, limits, self.rate,
                                    singular_deg=singular_deg, space=space)
        else:
            self.angles = ArmAngles(rob, self.labels, limits, arm=arm,
                                    shoulder_offset=shoulder_offset, elbow_width=elbow_width,
                                    singular_deg=singular_deg)
        # the filler keeps only the markers the angles need and their rigid donors; the
        # angles then read their markers from the kept columns
        filler = CausalFiller(self.labels, self.rate, **(filler_options or {}))
        self.filler, self.keep = filler.subset(sorted(set(self.angles.col.values())))
        kept = {int(c): k for k, c in enumerate(self.keep)}
        self.angles.col = {n: kept[c] for n, c in self.angles.col.items()}
        self.names = self.angles.names
        self.limits = limits.select(self.names)
        self.smooth = MovingAverage(len(self.names), taps=taps)
        b0, b1 = table_ranges(rob, self.names) if scale else (np.full(len(self.names), np.nan),) * 2
        self.scaled = np.flatnonzero(np.isfinite(b0))  # the joints with a human range
        self.cosine = (b0[self.scaled], b1[self.scaled], self.limits.lower[self.scaled],
                       self.limits.upper[self.scaled])
        self.pollard = pollard
        self.vmax = self.limits.velocity / self.rate
        self.amax = self.limits.acceleration / self.rate ** 2 if acceleration else None
        self.c1, self.c2 = 2.0 * math.sqrt(ks), ks
        self.theta = None
        self.g_lo, self.g_hi = guard_bounds(self.limits, guard_margin)
        self.saturate = FrameSaturation(self.g_lo, self.g_hi, knee) if saturate else None
        self.mode = limits_mode(self.amax, (self.g_lo, self.g_hi), len(self.names))
        home = home_pose(rob, limits, self.names)
        self.target = home.copy()
        self.tracker = Tracker(home, self.limits, dt=self.dt_out)
        # every adapted target, in order, when asked (a long stream would otherwise grow
        # a list without end)
        self.targets: list | None = [] if record else None
        self.last_t = -math.inf
        self.next_out = None
        self.last_out = -math.inf
        self.velocity = np.zeros(len(self.names))
        self._warm()

    def _warm(self) -> None:
        """Compile, or load from the cache, every kernel a frame calls, before the first
        frame (a cold compile takes seconds; loading, a few hundred milliseconds). No
        state changes."""
        self.angles.warm()
        self.filler.warm()
        n = len(self.names)
        mode, a, qlo, qhi = self.mode
        pollard_step(np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n), self.c1, self.c2,
                     self.vmax, a, qlo, qhi, mode)
        if self.saturate is not None:
            self.saturate(np.zeros(n))

    # ------------------------------------------------------------ stages
    def adapt(self, q: np.ndarray) -> np.ndarray:
        """The adapted target (before ruckig) for one frame's joint angles."""
        s = self.smooth.step(q)
        if self.scaled.size:
            s[self.scaled] = cosine_map(s[self.scaled], *self.cosine)
        if self.saturate is not None:
            s = self.saturate(s)
        # the forward Pollard filter (SPEC 5), from rest on the first frame; as off-line,
        # the output of frame k follows the samples up to frame k - 1
        if not self.pollard:
            return np.clip(s, self.g_lo, self.g_hi)
        if self.theta is None:
            self.theta, self.vF = s.copy(), np.zeros_like(s)
            self.last, self.last2 = s, s
        else:
            mode, a, qlo, qhi = self.mode
            pollard_step(self.theta, self.vF, self.last, self.last2, self.c1, self.c2,
                         self.vmax, a, qlo, qhi, mode)
            self.last2, self.last = self.last, s
        return np.clip(self.theta, self.g_lo, self.g_hi)

    @classmethod
    def from_config(cls, robot, labels, rate: float, config: dict | None = None, **options):
        """A retargeter with the parameters of a ``mocaptk retarget`` configuration (a
        partial dict, or ``load_config(paths, preserve="timing")``: a configuration
        resolved in the pose mode carries that mode's values), in its timing mode, each
        stage in its causal form: the causal filler for the rebuild, no marker low-pass, the moving
        average for either smoother (Butterworth's is zero-phase; a warning says so), the
        forward Pollard filter, ruckig instead of toppra. ``options`` (``rate_out``,
        ``space``, ...) are passed on."""
        from ..pipeline.settings import settings
        from ..robot import load_robot

        # real time cannot look ahead to slow down: it keeps the capture's timing
        c = settings(config or {}, {"retarget": {"preserve": "timing"}})
        rob = load_robot(robot) if isinstance(robot, str) else robot
        if c.smooth.filter == "butterworth":
            warnings.warn("real time smooths with the causal moving average ([smooth] taps); "
                          "the Butterworth filter is zero-phase, off-line only",
                          MocaptkWarning, stacklevel=2)
        if c.scale.method == "cosine" and c.scale.human != "table":
            raise MocaptkError("real time scales from the human-range table: [scale] human "
                               f"= {c.scale.human!r} needs the whole recording")
        return cls(rob, labels, rate, arm=c.ik.arm,
                   taps=1 if c.smooth.filter == "none" else c.smooth.taps,
                   ks=c.pollard.ks, scale=c.scale.method == "cosine",
                   saturate=c.saturate.enabled, knee=c.saturate.knee,
                   shoulder_offset=c.ik.shoulder_offset, elbow_width=c.ik.elbow_width,
                   limits=rob.limits(position=c.limits.position or None,
                                     velocity=c.limits.velocity or None),
                   pollard=c.pollard.enabled, acceleration=c.pollard.acceleration,
                   guard_margin=c.guard.margin,
                   base=c.ik.base or None, tip=c.ik.tip or None, **options)

    # ------------------------------------------------------------ the step
    def accepts(self, t: float) -> bool:
        """Whether a frame captured at ``t`` [s] is taken: a finite time after the last
        frame's, on a capture's clock (:meth:`step` ignores any other)."""
        return math.isfinite(t) and t > self.last_t and abs(t) <= MAX_T

    def step(self, t: float, frame: np.ndarray) -> list[dict]:
        """Take one frame (M, 3) [m], NaN where missing, captured at ``t`` [s]; return the
        commands due up to ``t``: ``{"t", "q", "qd"}`` with arrays in joint order."""
        x = np.asarray(frame, dtype=float)
        if x.shape != (len(self.labels), 3):
            raise DataError(f"frame must have shape ({len(self.labels)}, 3), got {x.shape}")
        if not self.accepts(t):
            return []  # late, duplicate or absurd: keep going toward the current target
        self.last_t = t
        filled = self.filler.step(x[self.keep])
        for q in self.angles.push(filled):
            if q is not None:
                self.target = self.adapt(q)
                if self.targets is not None:
                    self.targets.append(self.target)
        if self.next_out is None:
            self.next_out = t
        elif t - self.next_out > max(JUMP_S, JUMP_TICKS * self.dt_out):
            # a jump ahead in the input's clock is a discontinuity, not hours of commands
            # to catch up on: the command clock restarts at the new time
            warnings.warn(f"the input's time jumped from {self.last_out:.3f} s to {t:.6g} s;"
                          " the command clock restarts there", MocaptkWarning, stacklevel=2)
            self.next_out = t
        out = []
        while self.next_out <= t + 1e-12:
            q = self.tracker.step(self.target)
            self.velocity = np.array(self.tracker.out.new_velocity)
            out.append({"t": self.next_out, "q": q, "qd": self.velocity})
            self.last_out = self.next_out
            self.next_out += self.dt_out
        return out


def _urdf_arm(robot, base, tip, arm):
    """A plain URDF arm as a one-arm robot (``robot.chain.one_arm``), checked to fit the
    analytic chain: the numerical solver is not a per-frame real-time step."""
    from ..robot.arm_chain import arm_chain, pattern_problems
    from ..robot.chain import one_arm

    rob, side = one_arm(robot, base, tip, arm)
    problems = pattern_problems(arm_chain(rob, side))
    if problems:
        raise MocaptkError(f"{robot.urdf}: real time needs the analytic arm chain, which does "
                           f"not fit this arm: {'; '.join(problems)}")
    return rob, side
