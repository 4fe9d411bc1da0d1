"""leafgrip.analytic: bend lines of leaf-spring gripper fingers and the ideal objects they hold
(numpy and scipy only; never imports mujoco)."""

from .centred_circle import CentredCircleGrip, centred_circle_grip, largest_centred_radius
from .contact import ContactMeasure, Ellipse, Polygon, measure_contact
from .errors import BranchError, ConvergenceError, ParameterError
from .exact_grip import NaturalMoment
from .finger import Finger, Reinforcement, Support
from .fit import EllipseFit, axis_circle, fit_ellipse
from .grip import GripPrediction, GripSettings, solve_grip
from .gripper import (
    ARRANGEMENTS,
    MODELS,
    Arrangement,
    GripperConfig,
    LowerFinger,
    Model,
    bend_lines,
    smallest_stroke,
    stroke_sweep,
    upper_supports,
)
from .out_of_plane import CurvedStrip, HoldingForceZ, SlipEvent, StripSection, finger_strip, holding_force_z
from .polygon_fit import RectangleFit, TriangleFit, fit_rectangle, fit_triangle
from .pullout import PulloutCurve, PulloutOutcome, pullout
from .rod import BendLine, RodState, solve_finger
from .rollover import ContactLoad, RolloverCheck, non_rollover
from .thesis_fit import ThesisSettings

__all__ = [
    "NaturalMoment",
    "CurvedStrip",
    "HoldingForceZ",
    "SlipEvent",
    "StripSection",
    "holding_force_z",
    "finger_strip",
    "GripPrediction",
    "GripSettings",
    "solve_grip",
    "PulloutCurve",
    "PulloutOutcome",
    "pullout",
    "Arrangement",
    "Model",
    "smallest_stroke",
    "CentredCircleGrip",
    "centred_circle_grip",
    "largest_centred_radius",
    "ContactLoad",
    "RectangleFit",
    "RolloverCheck",
    "TriangleFit",
    "fit_rectangle",
    "fit_triangle",
    "non_rollover",
    "ContactMeasure",
    "Ellipse",
    "EllipseFit",
    "axis_circle",
    "Polygon",
    "ThesisSettings",
    "fit_ellipse",
    "measure_contact",
    "ARRANGEMENTS",
    "MODELS",
    "GripperConfig",
    "LowerFinger",
    "bend_lines",
    "stroke_sweep",
    "upper_supports",
    "BendLine",
    "BranchError",
    "ConvergenceError",
    "Finger",
    "ParameterError",
    "Reinforcement",
    "RodState",
    "Support",
    "solve_finger",
]
