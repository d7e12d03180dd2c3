"""Every per-frame computation of the IK, written once as a compiled (numba) kernel:
looped over frames off-line, called frame by frame in real time.

* :mod:`.vec`: vector algebra and the Paden-Kahan subproblems;
* :mod:`.markers`: Plug-in Gait markers to the thorax frame and an arm's segments;
* :mod:`.arm7`: the 7-DoF frame chain, step by step;
* :mod:`.arm4`: the pitch-roll-yaw-roll arm (Pepper, NAO);
* :mod:`.legs`: NAO's legs;
* :mod:`.links`: forward kinematics of link directions (the pose error).

Compiled code is cached on disk (numba's ``cache=True``): beside the package where it
can write there, else in the user's cache directory, or in ``NUMBA_CACHE_DIR`` when
set. :func:`warm` compiles (or loads) them all.
"""

from __future__ import annotations


def warm() -> None:
    """Compile, or load from the cache, every kernel the real-time step calls, on a
    small input, so that the first real frame does not pay for it."""
    from . import warmup

    warmup.run()
