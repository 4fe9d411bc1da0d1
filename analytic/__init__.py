"""leafgrip.analytic: large-deflection bend lines of leaf-spring gripper fingers (numpy/scipy only)."""

from .errors import BranchError, ConvergenceError, ParameterError
from .finger import Finger, Reinforcement, Support
from .gripper import ARRANGEMENTS, MODELS, GripperConfig, LowerFinger, bend_lines, stroke_sweep, upper_supports
from .rod import BendLine, RodState, solve_finger

__all__ = [
    "ARRANGEMENTS", "MODELS", "GripperConfig", "LowerFinger", "bend_lines", "stroke_sweep", "upper_supports",
    "BendLine", "BranchError", "ConvergenceError", "Finger", "ParameterError", "Reinforcement",
    "RodState", "Support", "solve_finger",
]
