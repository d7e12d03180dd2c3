"""Motion adaptation, each stage ``JointTrajectory -> JointTrajectory``: smoothing, cosine
range scaling, smooth saturation into the range, the Pollard velocity filter and the
position guard."""

from ._checks import require_finite, split_finite
from .guard import guard
from .pollard import pollard, pollard_pass
from .saturate import saturate, saturate_array
from .scale import cosine_map, cosine_scale, human_ranges
from .smooth import MovingAverage, butterworth, moving_average

__all__ = ["MovingAverage", "butterworth", "cosine_map", "cosine_scale", "guard",
           "human_ranges", "moving_average", "pollard", "pollard_pass", "require_finite",
           "saturate", "saturate_array", "split_finite"]
