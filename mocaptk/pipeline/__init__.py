"""The whole job, composed: ``retarget`` (read, rebuild, IK, adaptation, timing), its
configuration and its fidelity report."""

from .config import TEMPLATE, defaults, load_config, merge
from .fidelity import fidelity, fidelity_table
from .retarget import RetargetResult, retarget

__all__ = ["TEMPLATE", "RetargetResult", "defaults", "fidelity", "fidelity_table",
           "load_config", "merge", "retarget"]
