"""Configuration of ``mocaptk retarget``: a commented TOML, every parameter with its
default. Several files merge in order, so a trial's file overrides a session's.

Two modes set the adaptation's defaults before any file is merged (``[retarget]
preserve``): ``"pose"`` keeps the human's pose wherever the robot reaches it and re-times
the motion where the limits require it; ``"timing"`` plays at the capture's own clock and
gives up amplitude only where the human is faster than the robot. A preset (``[retarget]
preset``) then sets a whole published chain: ``"paper001"`` is paper 001's moving average,
cosine range scaling and Pollard filter, for comparison. A file's or the caller's own
values override both.
"""

from __future__ import annotations

import copy
import tomllib
from pathlib import Path

from ..errors import ConfigError
from ..resources import read_toml

TEMPLATE = '''\
# mocaptk retarget configuration. Every parameter is shown with its default in the
# default mode (preserve = "pose"). The lines that start with "#~" take their default
# from the mode or the preset (preserve = "timing", preset = "paper001" set others):
# remove the "#~ " to pin one whatever the mode. Files merge in order:
#   mocaptk retarget IN --config session.toml --config trial.toml
# (the trial's values override the session's).

[retarget]
preserve = "pose"       # pose: the human's pose, slowed only where the limits require it
                        # timing: the capture's clock (1.0x), amplitude given up where the
                        # human is faster than the robot
preset = ""             # "" | paper001 (moving average, cosine scaling, Pollard: paper 001)

[rebuild]
enabled = true          # fill marker gaps before the IK (mocaptk clean)
method = "auto"         # auto | spline | rigid | lowrank | linear
max_gap = "0.5s"        # longest gap bridged by interpolation ("none": no limit)

[denoise]
#~ cutoff_hz = 6.0         # [mode] marker low-pass before the IK, zero lag (0: off)

[ik]
arm = "both"            # iCub / URDF arms: left | right | both
solver = "auto"         # auto | analytic | numerical
method = "model"        # Pepper: model (exact inverse of its arm) | paper (paper 000)
shoulder_offset = 0.0   # Plug-in Gait shoulder offset, m (0: the LSHO marker itself)
elbow_width = 0.0       # Plug-in Gait elbow width, m (0: the LELB marker itself)
base = ""               # URDF arm: base link
tip = ""                # URDF arm: hand link
upper_body = false      # NAO: the arms and head only, the legs held standing (no leg markers)

[limits]
position = ""           # limit profiles ("": the robot's default; mocaptk robots NAME)
velocity = ""

[smooth]
#~ filter = "butterworth"  # [mode] butterworth | moving_average | none (marker noise only)
cutoff_hz = 6.0         # Butterworth cut-off (zero lag, forward-backward)
order = 4
taps = 4                # moving average length (paper 001: 4)
#~ zero_phase = true       # [mode] moving average forward-backward (false: causal, as paper 001)

[scale]
#~ method = "none"         # [mode] none | cosine (paper 001 eq. 35: compresses the whole range)
human = "table"         # table (formats/human_rom.toml where the robot maps it) | recording

[saturate]
#~ enabled = true          # [mode] bend angles past a limit smoothly onto it (nearest reachable)
knee_deg = 4.0          # width of the rounded corner inside each end of the range

[pollard]
#~ enabled = false         # [mode] (timing: true) velocity filter, forward and backward averaged
direction = "both"      # both (off-line, no lag) | forward (causal) | backward
ks = 0.25               # stiffness per frame^2, in (0, 1)
#~ acceleration = true     # [mode] also clip the acceleration at the robot's limit

[guard]
margin_deg = 0.5        # final clamp, inside each end of the range

[balance]
enabled = "auto"        # auto | on | off. A robot with a [balance] table (NAO): the centre
                        # of mass kept over the supporting foot or feet, the ZMP inside
                        # them, balanced moves from and to home. auto: where it can (a
                        # full-body recording, z up, toppra timing), else a warning
margin_mm = 10.0        # the centre of mass's ground projection this far inside the soles
zmp_margin_mm = 10.0    # the moving robot's ZMP (every link's motion) this far inside:
                        # slower there
threshold_mm = 35.0     # feet heights within this of each other: both feet support...
foot_speed_mps = 0.4    # ...unless one moves faster than this over the floor (stepping;
                        # 0: the heights alone, paper 002's rule)
hold_feet = true        # both feet down: neither slides (each stays where it came down)
land_ms = 100.0         # a landing (lifting) leg is led into (out of) the pose it stands
                        # in over this much (0: put flat from the frame it comes down)

[timing]
#~ method = "toppra"       # [mode] (timing: none) toppra | decimate | none (the capture's clock)
timing = "human"        # human (never faster than the capture) | optimal
rate_hz = 0.0           # output rate (0: the recording's)
decimate = 5            # method = "decimate": keep every n-th frame (paper 000)

[moves]
home = true             # jerk-limited moves from the home pose and back (ruckig)

[export]
rates = true            # write {joint}.vel / {joint}.acc columns
'''


PRESERVE = ("pose", "timing")

# what each mode changes in the defaults (the template shows "pose")
MODES = {
    "pose": {},
    "timing": {"pollard": {"enabled": True}, "timing": {"method": "none"}},
}
PRESETS = {
    "": {},
    # paper 001's chain as printed: the causal 4-tap moving average (eq. 24), cosine
    # range scaling (eq. 35), the Pollard filter forward and backward (eq. 25-33) on the
    # capture's clock, velocity-limited only
    "paper001": {"denoise": {"cutoff_hz": 0.0},
                 "smooth": {"filter": "moving_average", "taps": 4, "zero_phase": False},
                 "scale": {"method": "cosine"}, "saturate": {"enabled": False},
                 "pollard": {"enabled": True, "direction": "both", "acceleration": False},
                 "timing": {"method": "none"}},
}


def defaults() -> dict:
    """The default configuration (``preserve = "pose"``, no preset) as a dict: the
    template with its mode-dependent ``#~`` lines read too."""
    return tomllib.loads(TEMPLATE.replace("\n#~ ", "\n"))


def resolve(*overrides: dict, where: str = "retarget configuration") -> dict:
    """The defaults, then the mode and the preset the ``overrides`` choose (the last one
    that names them wins), then every override in order."""
    base = defaults()
    choice = dict(base["retarget"])
    for o in overrides:
        choice.update({k: v for k, v in (o.get("retarget") or {}).items() if k in choice})
    if choice["preserve"] not in PRESERVE:
        raise ConfigError(f"{where}: [retarget] preserve must be {' or '.join(PRESERVE)}, "
                           f"not {choice['preserve']!r}")
    if choice["preset"] not in PRESETS:
        raise ConfigError(f"{where}: [retarget] preset must be one of "
                           f"{', '.join(repr(p) for p in PRESETS)}, not {choice['preset']!r}")
    cfg = merge(base, MODES[choice["preserve"]], "mode")
    cfg = merge(cfg, PRESETS[choice["preset"]], "preset")
    for o in overrides:
        cfg = merge(cfg, o, where)
    cfg["retarget"].update(choice)
    return cfg


def merge(base: dict, override: dict, where: str) -> dict:
    """``override`` on top of ``base``; unknown sections or keys are errors."""
    out = copy.deepcopy(base)
    for section, values in override.items():
        if section not in out or not isinstance(values, dict):
            raise ConfigError(f"{where}: unknown section [{section}]; sections are: "
                               f"{', '.join(out)}")
        for key, value in values.items():
            if key not in out[section]:
                raise ConfigError(f"{where}: [{section}] has no parameter {key!r}; it has: "
                                   f"{', '.join(out[section])}")
            out[section][key] = value
    return out


def load_config(paths=(), *, preserve: str | None = None, preset: str | None = None) -> dict:
    """The defaults with each file of ``paths`` merged on top, in order; ``preserve`` and
    ``preset`` (the command line's) override the files' ``[retarget]`` choice."""
    files = []
    for p in paths:
        p = Path(p)
        data = read_toml(p, "configuration file")
        merge(defaults(), data, str(p))  # unknown keys are named with the file
        files.append(data)
    cli = {k: v for k, v in (("preserve", preserve), ("preset", preset)) if v is not None}
    return resolve(*files, {"retarget": cli} if cli else {})
