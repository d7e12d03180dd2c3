"""mocaptk: human motion capture in, robot joint trajectories out.

The library is a set of pure functions over two data types, :class:`Markers` and
:class:`JointTrajectory`; readers and writers live in :mod:`mocaptk.io`.
"""

import logging

__version__ = "0.1.0"

# before any kernel is defined: where the compiled kernels are cached
from .kernel_cache import configure as _configure_kernel_cache  # noqa: E402

_configure_kernel_cache(__version__)

from .errors import (ConfigError, DataError, FormatError, MocaptkError, MocaptkWarning,
                     OutputExistsError, SameFileError, UnsupportedFormatError)
from .markers import Analog, Event, Markers, PointChannels
from .trajectory import JointTrajectory

logging.getLogger(__name__).addHandler(logging.NullHandler())

__all__ = [
    "Analog", "ConfigError", "DataError", "Event", "FormatError", "JointTrajectory", "Markers",
    "MocaptkError", "MocaptkWarning", "OutputExistsError", "PointChannels",
    "SameFileError", "UnsupportedFormatError", "__version__",
]
