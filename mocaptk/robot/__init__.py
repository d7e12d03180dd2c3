"""Robot models: kinematics (URDF via yourdfpy and Pinocchio), limits and retarget maps."""

from .limits import Limits, load_limits
from .model import Robot, builtin_robots, joint_axis, load_robot, write_urdf

__all__ = ["Limits", "Robot", "builtin_robots", "joint_axis", "load_limits", "load_robot", "write_urdf"]
