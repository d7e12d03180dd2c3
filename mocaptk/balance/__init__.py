"""NAO's balance (paper 002, section 2; SPEC section 8): which leg supports the body
(:mod:`.support`), the centre of mass over the feet (:mod:`.com`, Pinocchio), and the
correction that keeps it inside the support polygon (:mod:`.correct`)."""

from .com import Body, margin
from .correct import balance, correct_pose
from .support import BOTH, LEFT, NAMES, RIGHT, SupportQueue, foot_heights, support_legs

__all__ = ["BOTH", "Body", "LEFT", "NAMES", "RIGHT", "SupportQueue", "balance",
           "correct_pose", "foot_heights", "margin", "support_legs"]
