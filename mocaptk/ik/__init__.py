"""Joint angles from markers: frame-chain analytic IK for 7-DoF arms (iCub or any URDF
arm), a Pinocchio numerical solver to check it, and the vector-angle methods for Pepper
and NAO."""

from .angles import joint_angles
from .arm import SOLVERS, arm_angles
from ..robot.arm_chain import ArmChain, arm_chain
from .arm7 import solve_arm
from .nao import nao_angles
from .pepper import pepper_angles
from .frames import thorax_frame
from .segments import ArmVectors, arm_vectors

__all__ = ["SOLVERS", "ArmChain", "ArmVectors", "arm_angles", "arm_chain", "arm_vectors",
           "joint_angles", "nao_angles", "pepper_angles", "solve_arm", "thorax_frame"]
