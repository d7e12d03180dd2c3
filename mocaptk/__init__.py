"""mocaptk: human motion capture in, robot joint trajectories out.

The library is a set of pure functions over two data types, :class:`Markers` and
:class:`JointTrajectory`; readers and writers live in :mod:`mocaptk.io`.
"""

import logging

from .errors import (ConfigError, DataError, FormatError, MocaptkError, MocaptkWarning,
                     OutputExistsError, SameFileError, UnsupportedFormatError)
from .markers import Analog, Event, Markers, PointChannels
from .trajectory import JointTrajectory

__version__ = "0.1.0"

logging.getLogger(__name__).addHandler(logging.NullHandler())

__all__ = [
    "Analog", "ConfigError", "DataError", "Event", "FormatError", "JointTrajectory", "Markers",
    "MocaptkError", "MocaptkWarning", "OutputExistsError", "PointChannels",
    "SameFileError", "UnsupportedFormatError", "__version__",
]
