"""leafgrip.design: a gripper for a given object (the thesis's final goal, object 2 -> gripper
geometry). ``load_design`` reads a ``[design]`` TOML file, ``search`` finds the designs, ``evaluate``
scores one; ``leafgrip design`` runs it all and writes the design report (docs/design.md)."""

from .evaluate import Design, Evaluation, evaluate, place_object
from .problem import (
    Bounds,
    DesignProblem,
    DesignSpace,
    Requirements,
    SearchSettings,
    StripSpec,
    TargetObject,
    load_design,
    problem_from_dict,
)

__all__ = [
    "Bounds",
    "Design",
    "DesignProblem",
    "DesignSpace",
    "Evaluation",
    "Requirements",
    "SearchSettings",
    "StripSpec",
    "TargetObject",
    "evaluate",
    "load_design",
    "place_object",
    "problem_from_dict",
]
