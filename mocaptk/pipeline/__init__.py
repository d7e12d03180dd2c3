"""The whole job, composed: ``retarget`` (read, rebuild, IK, adaptation, timing), its
configuration and its fidelity report."""

from .config import PRESERVE, PRESETS, TEMPLATE, defaults, load_config, merge, resolve
from .fidelity import fidelity, fidelity_table
from .retarget import RetargetResult, retarget

__all__ = ["PRESERVE", "PRESETS", "TEMPLATE", "RetargetResult", "defaults", "fidelity",
           "fidelity_table", "resolve",
           "load_config", "merge", "retarget"]
