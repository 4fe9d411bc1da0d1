"""What a simulated run measured: frozen results with read-only arrays (SI: m, N, rad, s).

``GripResult`` holds the geometric contact as the analytic side's ``ContactMeasure`` (the same
definition, measured on the simulated surfaces), the force-carrying ``Contacts`` and the two
``PullTest`` curves; ``PullOutcome`` says how a pull ended, as a value a caller compares, not text
to match."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np

from ..analytic.contact import ContactMeasure, HasContact
from ..analytic.frozen import FrozenMap, ReadOnlyArrays, TextEnum, freeze_arrays
from ..analytic.gripper import GripperConfig
from .settings import SimSettings


class PullOutcome(TextEnum):
    """How a pull test ended. ``left_grip``: whether the object slid (z) or came out (x)."""

    SLID = "slid"
    """z: the object slid steadily through the sliding window; the value is the mean sliding force."""
    STICK_SLIP = "stick-slip"
    """z: it jumped or stuck again; the value is the largest force before its first slip."""
    NOT_SLID = "not slid"
    """z: it did not slide through the window in time; the value, the largest force, is a lower bound."""
    PASSED_BASE = "passed the base"
    """x: its right edge passed the base: it came out of the grip."""
    RELEASED = "released"
    """x: no finger touched it for RELEASE_STEPS steps: released inside the lens."""
    JAMMED = "jammed"
    """x, pose held: the pull force passed JAM_FORCE times N_total; a lower bound."""
    STILL_HELD = "still held"
    """x: still held at the end of the path; a lower bound."""

    @property
    def left_grip(self) -> bool:
        return self in (PullOutcome.SLID, PullOutcome.STICK_SLIP, PullOutcome.PASSED_BASE, PullOutcome.RELEASED)


@dataclass(frozen=True)
class Contacts(ReadOnlyArrays):
    """Every finger-object contact: ``finger`` 0 upper / 1 lower, ``s`` arc length on that finger (m),
    ``point`` (K, 3) (m), ``normal`` (K, 3) unit normal from the finger to the object,
    ``normal_force`` and ``friction_force`` (K,) (N, from mj_contactForce), ``depth`` (K,) penetration (m)."""

    finger: np.ndarray
    s: np.ndarray
    point: np.ndarray
    normal: np.ndarray
    normal_force: np.ndarray
    friction_force: np.ndarray
    depth: np.ndarray

    def __post_init__(self):
        freeze_arrays(self)

    @classmethod
    def empty(cls) -> "Contacts":
        z = np.zeros(0)
        return cls(np.zeros(0, dtype=int), z, np.zeros((0, 3)), np.zeros((0, 3)), z, z, z)

    def __len__(self) -> int:
        return len(self.s)

    def to_dict(self) -> dict:
        return {f.name: getattr(self, f.name).tolist() for f in fields(self)}


@dataclass(frozen=True)
class PullTest(ReadOnlyArrays):
    """A pull test: ``force`` (N) against ``displacement`` of the object (m) at ``time`` (s simulated);
    ``value``: the reported force (N; F_z: the mean sliding force, F_x: the peak); ``outcome``: how
    the pull ended; ``criterion``: how ``value`` was found, in words; ``rate``: N/s (z) or m/s (x)
    of the ramp. ``normal_force``: the total contact normal force (N) at each sample (the mean over
    the steps since the last one). z pull only: ``normal_force_at_value``, that force where
    ``value`` was read (its mean over the sliding window, or at the largest force before a slip):
    friction pulls the fingers along z with the object, which changes N, so value / (mu
    normal_force_at_value) checks Coulomb's law apart from that.
    ``finger_z`` (2, vertices): each finger's (upper, lower) vertex z displacement (m) from the
    grip's where ``value`` was read (the mean over the sliding window, or at the largest force
    before a slip), at the vertices' reference arc lengths ``finger_s`` (2, vertices; m from the
    base; the end edges are clamped). ``finger_twist`` (2, free edges): each flex finger's edge
    twist about its tangent (rad, right-handed towards the drive) from the grip's, read alike, at
    the edges' midpoints ``finger_twist_s`` (m; None for cable fingers)."""

    direction: str
    time: np.ndarray
    force: np.ndarray
    displacement: np.ndarray
    value: float
    outcome: PullOutcome
    criterion: str
    rate: float
    normal_force: np.ndarray | None = None
    normal_force_at_value: float | None = None
    finger_z: np.ndarray | None = None
    finger_s: np.ndarray | None = None
    finger_twist: np.ndarray | None = None
    finger_twist_s: np.ndarray | None = None

    def __post_init__(self):
        freeze_arrays(self)

    @property
    def left_grip(self) -> bool:
        """The object slid (z) or came out of the grip (x)."""
        return self.outcome.left_grip

    def to_dict(self) -> dict:
        return {
            "direction": self.direction,
            "value": self.value,
            "outcome": self.outcome.value,
            "criterion": self.criterion,
            "rate": self.rate,
            "left_grip": self.left_grip,
            "normal_force_at_value": self.normal_force_at_value,
            "time": self.time.tolist(),
            "force": self.force.tolist(),
            "displacement": self.displacement.tolist(),
            "normal_force": None if self.normal_force is None else self.normal_force.tolist(),
            "finger_z": None if self.finger_z is None else self.finger_z.tolist(),
            "finger_s": None if self.finger_s is None else self.finger_s.tolist(),
            "finger_twist": None if self.finger_twist is None else self.finger_twist.tolist(),
            "finger_twist_s": None if self.finger_twist_s is None else self.finger_twist_s.tolist(),
        }


@dataclass(frozen=True)
class GripResult(HasContact, ReadOnlyArrays):
    """What one simulated run measured (SI: m, N, rad, s).

    centerlines: (upper, lower) (N, 2) centreline points at ``arc_lengths`` (s from 0 at the base to L
    at the drive, the support points included). drive_force: x force the drive carriage exerts on the
    fingers (negative: pushing towards the base). stroke: the drive's actual stroke. contacts: every
    finger-object contact. contact: the geometric contact of the simulated surfaces (centreline
    offset by t/2, interpolated between vertices) within ``delta_c`` of the object at its simulated
    pose (None without an object); ``contact_length``, ``contact_lengths`` and ``contact_intervals``
    read it. contact_extent: per finger, the arc-length extent of the force-carrying contacts.
    normal_force_total: the contact normal forces summed, averaged over the measurement.
    pull_z: the z pull (``holding_force_z``, its value: the mean sliding force, or the largest
    force, a lower bound, when it did not slide in time); pull_x: the -x pull (``pullout_force_x``,
    its peak); None without an object or when not run. object_pose: (x, y, angle) of the object's
    centre (None without one). holder_force: (Fx, Fy, Mz) (N, N m about the object's centre) that
    the locks exert on an object whose pose is held (None when it is free). diagnostics
    (read-only): constraint errors, penetration, settling, wall time and real-time factor.
    """

    config: GripperConfig
    settings: SimSettings
    preload: float
    stroke: float
    centerlines: tuple[np.ndarray, np.ndarray]
    arc_lengths: tuple[np.ndarray, np.ndarray]
    drive_force: float
    contacts: Contacts
    contact: ContactMeasure | None = None
    contact_extent: tuple[float, float] = (0.0, 0.0)
    normal_force_total: float = 0.0
    pull_z: PullTest | None = None
    pull_x: PullTest | None = None
    object_pose: tuple[float, float, float] | None = None
    holder_force: tuple[float, float, float] | None = None
    delta_c: float = 0.0
    diagnostics: Mapping[str, Any] = field(default_factory=FrozenMap)

    def __post_init__(self):
        freeze_arrays(self)
        object.__setattr__(self, "diagnostics", FrozenMap(self.diagnostics))

    @property
    def holding_force_z(self) -> float | None:
        return None if self.pull_z is None else self.pull_z.value

    @property
    def pullout_force_x(self) -> float | None:
        return None if self.pull_x is None else self.pull_x.value

    def summary(self) -> dict:
        """The scalar results (JSON-ready)."""
        return {
            "stroke": self.stroke,
            "preload": self.preload,
            "drive_force": self.drive_force,
            "contact_length": self.contact_length,
            "contact_lengths": list(self.contact_lengths),
            "contact_extent": list(self.contact_extent),
            "normal_force_total": self.normal_force_total,
            "holding_force_z": self.holding_force_z,
            "pullout_force_x": self.pullout_force_x,
            "object_pose": None if self.object_pose is None else list(self.object_pose),
            "holder_force": None if self.holder_force is None else list(self.holder_force),
            "contacts": len(self.contacts),
            "delta_c": self.delta_c,
            "diagnostics": dict(self.diagnostics),
        }
