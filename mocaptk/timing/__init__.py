"""Timing: toppra re-timing (off-line), ruckig home moves and on-line tracking, and
paper 000's decimation as a baseline."""

from .moves import Tracker, home_pose, move, with_home_moves
from .retime import TIMINGS, decimate, retime

__all__ = ["TIMINGS", "Tracker", "decimate", "home_pose", "move", "retime", "with_home_moves"]
