"""Configuration of ``mocaptk retarget``: a commented TOML, every parameter with its
default. Several files merge in order, so a trial's file overrides a session's."""

from __future__ import annotations

import copy
import tomllib
from pathlib import Path

from ..errors import MocaptkError

TEMPLATE = '''\
# mocaptk retarget configuration. Every parameter is shown with its default.
# Files merge in order: mocaptk retarget IN --config session.toml --config trial.toml
# (the trial's values override the session's).

[rebuild]
enabled = true          # fill marker gaps before the IK (mocaptk clean)
method = "auto"         # auto | spline | rigid | lowrank | linear
max_gap = "0.5s"        # longest gap bridged by interpolation ("none": no limit)

[ik]
arm = "both"            # iCub / URDF arms: left | right | both
solver = "auto"         # auto | analytic | numerical
method = "model"        # Pepper: model (exact inverse of its arm) | paper (paper 000)
shoulder_offset = 0.0   # Plug-in Gait shoulder offset, m (0: the LSHO marker itself)
elbow_width = 0.0       # Plug-in Gait elbow width, m (0: the LELB marker itself)
base = ""               # URDF arm: base link
tip = ""                # URDF arm: hand link

[limits]
position = ""           # limit profiles ("": the robot's default; mocaptk robots NAME)
velocity = ""

[smooth]
filter = "butterworth"  # butterworth | moving_average | none
cutoff_hz = 6.0         # Butterworth cut-off (zero lag, forward-backward)
order = 4
taps = 4                # moving average length (paper 001: 4)

[scale]
method = "cosine"       # cosine (paper 001 eq. 35) | none
human = "table"         # table (formats/human_rom.toml where the robot maps it) | recording

[pollard]
enabled = true
direction = "both"      # both (off-line, no lag) | forward (causal) | backward
ks = 0.25               # stiffness per frame^2, in (0, 1)
acceleration = false    # also clip the acceleration (toppra slows down for it instead)

[guard]
margin_deg = 0.5        # final clamp, inside each end of the range

[timing]
method = "toppra"       # toppra | decimate | none
timing = "human"        # human (never faster than the capture) | optimal
rate_hz = 0.0           # output rate (0: the recording's)
decimate = 5            # method = "decimate": keep every n-th frame (paper 000)

[moves]
home = true             # jerk-limited moves from the home pose and back (ruckig)

[export]
rates = true            # write {joint}.vel / {joint}.acc columns
'''


def defaults() -> dict:
    """The default configuration as a dict."""
    return tomllib.loads(TEMPLATE)


def merge(base: dict, override: dict, where: str) -> dict:
    """``override`` on top of ``base``; unknown sections or keys are errors."""
    out = copy.deepcopy(base)
    for section, values in override.items():
        if section not in out or not isinstance(values, dict):
            raise MocaptkError(f"{where}: unknown section [{section}]; sections are: "
                               f"{', '.join(out)}")
        for key, value in values.items():
            if key not in out[section]:
                raise MocaptkError(f"{where}: [{section}] has no parameter {key!r}; it has: "
                                   f"{', '.join(out[section])}")
            out[section][key] = value
    return out


def load_config(paths=()) -> dict:
    """The defaults with each file of ``paths`` merged on top, in order."""
    cfg = defaults()
    for p in paths:
        p = Path(p)
        try:
            with open(p, "rb") as f:
                cfg = merge(cfg, tomllib.load(f), str(p))
        except FileNotFoundError:
            raise MocaptkError(f"{p}: no such configuration file") from None
        except tomllib.TOMLDecodeError as exc:
            raise MocaptkError(f"{p}: not valid TOML: {exc}") from None
    return cfg
