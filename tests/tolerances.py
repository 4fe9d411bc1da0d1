"""Every tolerance the tests use, in one place, with what it bounds and why it is that size.

Lengths in units of the finger length L, forces relative to the load unless said otherwise.
"""

# Closed forms (issue 2): the solver at its default tolerance against the elliptic-integral elastica.
POSITION = 1e-8
"""Largest position difference from the closed-form shape, in L."""
FORCE_REL = 1e-7
"""Drive force difference from the closed form, relative to the axial load."""
MOMENT_REL = 1e-7
"""Clamp moment difference from the closed form, relative to P L."""

# Physics checks on configurations without a closed form.
EQUILIBRIUM = 1e-9
"""Moment balance of every sub-piece [0, s] of a finger, relative to P L (spectral quadrature)."""
SUPPORT = 1e-10
"""End position / clamp angle mismatch, in L and rad."""
ENERGY_REL = 1e-6
"""dU/dd by central differences (step 1e-4 L, error ~ h^2 U''') against the drive force."""
IMAGE = 1e-9
"""Directly solved lower finger against the mirrored / rotated upper one, in L."""

STIFF_FACTOR = 1e6
"""A reinforced segment this stiff must stay straight within its elastic sagitta M_max l^2/(8 z EI)."""
STRAIGHT_MARGIN = 1.5
"""Allowed excess over that sagitta bound (the bound is exact only for a uniform moment)."""

ERROR_CONTROL = 10.0
"""The error against a tol = 1e-13 reference may be at most this many times the requested tol."""

SOLVE_BVP = 1e-7
"""Spectral solver against scipy's solve_bvp at tol 1e-10 on problems without a closed form, in L."""

# Contact geometry and ideal objects (issue 3).
DISTANCE = 1e-12
"""Point-to-ellipse distance against the foot point constructed on the ellipse, in L."""
CONTACT_LENGTH_REL = 1e-4
"""Contact length against a closed form (a line tangent to a circle), relative, 1601 samples."""
FIT_RECOVERY = 1e-4
"""A fit on surfaces built from a known ellipse arc recovers centre and axes to this, in L (issue 3)."""
