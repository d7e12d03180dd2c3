"""Arm inverse dynamics from monocular pose (paper 003; SPEC section 9): shoulder and
elbow torques from MediaPipe landmarks and a camera.

>>> from mocaptk.dynamics import arm_dynamics, Camera        # doctest: +SKIP
>>> fit = arm_dynamics(landmarks, side="left", camera=Camera.from_fov(60, 1280, 720))

Modules: :mod:`.body` (segments, de Leva), :mod:`.model` (the Pinocchio arm), :mod:`.ik`
(task-priority IK), :mod:`.camera` (pinhole, the shoulder's track), :mod:`.fit` (the
sparse least-squares problem), :mod:`.arm` (the steps in order), :mod:`.export`.
"""

from .arm import ArmDynamics, arm_dynamics
from .body import ArmBody, Segment, arm_body, read_body
from .camera import Camera
from .export import write_dynamics
from .fit import Noise

__all__ = ["ArmBody", "ArmDynamics", "Camera", "Noise", "Segment", "arm_body",
           "arm_dynamics", "read_body", "write_dynamics"]
