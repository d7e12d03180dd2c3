"""Every per-frame computation of the IK, written once as a compiled (numba) kernel:
looped over frames off-line, called frame by frame in real time.

* :mod:`.vec`: vector algebra and the Paden-Kahan subproblems;
* :mod:`.markers`: Plug-in Gait markers to the thorax frame and an arm's segments;
* :mod:`.arm7`: the 7-DoF frame chain, step by step;
* :mod:`.arm4`: the pitch-roll-yaw-roll arm (Pepper, NAO);
* :mod:`.legs`: NAO's legs;
* :mod:`.links`: forward kinematics of link directions (the pose error).

Compiled code is cached on disk (numba's ``cache=True``): beside the package where it
can write there, else in the user's cache directory (``~/.cache/numba`` or the platform's
own), or in ``NUMBA_CACHE_DIR`` when set. The first run compiles; later runs load.
"""
