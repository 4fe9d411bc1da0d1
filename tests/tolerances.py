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

# Simulation (issue 4). The simulation's own discretisation error is what the first two bound;
# the rest bound how much a speed-up option or the start may move the static answer.
SIM_SHAPE_L = 5e-3
"""Largest centreline distance, simulated (40 elements) vs analytic bend line, in L (the issue's 0.5%)."""
SIM_DRIVE_FORCE_REL = 0.02
"""Drive force, simulated (40 elements) vs analytic, relative (the issue's 2%)."""
SIM_CONVERGENCE_ORDER = 1.7
"""Least observed order of the centreline error between successive refinements (the rod model is
second order: measured 1.98-2.02 over 10-160 elements)."""
GRADED_GAIN = 0.15
"""A graded mesh's normal-force error over a uniform one's at the same elements (40), both against
uniform 160, on the element-D rectangle held on its corners (measured 0.08: 73.4 and 143.2 N
against 71.1 N)."""
SIM_STATIC_SHAPE_L = 2e-5
"""Largest centreline change from a speed-up option (mass scaling, drag, timestep) or another start,
in L (measured up to 1e-5 L)."""
SIM_STATIC_FORCE_REL = 2e-4
"""Drive force change from the same, relative (measured up to 6e-5)."""
SIM_GRIP_FORCE_REL = 3e-3
"""Total normal force of a grip changed by mass scaling, drag, contact time constant or the start,
relative (measured up to 8e-4: the grip is stiff, micrometres of shape move it)."""
SIM_PENETRATION_T = 0.1
"""Largest finger-object penetration, in strip thicknesses (the issue's 10% of t)."""
SIM_OBJECT_BALANCE = 1e-3
"""Resultant of the contact forces on a settled object, relative to the total normal force."""
SIM_MID_WIDTH = 1e-3
"""The finger-object contacts' distance from the rods' mid-width line z = 0, in strip widths: every
object meets the strip there, as the analytic object does (measured 1e-5 for the cylinder, 1.8e-4
for the rectangle's mesh prism; a box's contacts sit at both edges, 0.5)."""
SIM_FRICTIONLESS = 1e-5
"""Tangential contact force of the frictionless in-plane settle, relative to the total normal force
(MuJoCo's regularisation leaves ~3e-6)."""
SIM_MIRROR_L = 1e-9
"""Upper against mirrored lower centreline in a symmetric gripper, in L."""
SIM_HELD_POSE_L = 1e-6
"""How far the locks of a held object may let its centre move, in L."""
SIM_FRICTION_SCALING = 0.03
"""F_z(mu) / F_z(mu / 2) may differ from 2 by this (friction is Coulomb, regularised)."""
SIM_PULL_START_REL = 0.01
"""N where the z pull starts against N of the grip: the z pull takes the object's armature off
(mj_setConst recomputes the constraint softness for its own inertia, softer) and settles again with
friction on (default circle at 40 elements: 11.453 against 11.483 N, -0.26%), or keeps it where N
would move by more than sim.protocol.Z_PULL_SINK_REL (the same 1%)."""
SIM_X_PULL_START_REL = 0.03
"""N and the lock force where a slow x pull of a held object starts, against N and the holder
force of its grip: the fingers lag the receding object by the pull speed times their relaxation
time (drag 10/s on vertex masses scaled 1e5: about 0.24 s), 12 um at 5e-4 L/s, about 2% of N on a
3 mm circle near the drive end (measured -1.8% at 40 elements, -1.6% at 80; -39% with the object's
armature taken off for the pull)."""
SIM_SLIDING_FORCE_REL = 0.03
"""The simulated F_z against Coulomb's mu N_total, N of the grip or N measured where F_z was read
(default circle at 40 elements, with the model's constants recomputed after the object's armature
is removed: it holds until 1.011 mu N (mu 0.5) and 1.015 mu N (mu 0.25), then slips at once at over
360 times the spring's speed; before that fix it crept and slid steadily at 0.985-0.993 mu N)."""

# Analytic grip condition (issue 5).
GRIP_BALANCE = 1e-6
"""Resultant force on the held object relative to the total normal force (and moment relative to
N_total times its size): the KKT multipliers balance to the solver's tolerance."""
GRIP_ZERO_PRELOAD = 1e-3
"""Force on the ideal object at delta_d = 0, relative to the delta_d = -0.005 L grip (measured: 0)."""
GRIP_LOAD_SHAPE_L = 1e-4
"""delta_d = 0 grip centrelines against the spectral load condition at 80 elements, in L (measured
2.3e-4, 5.8e-5, 1.5e-5 L at 40, 80, 160: second order)."""
GRIP_LOAD_FORCE_REL = 2e-3
"""Its drive force against the load condition's at 80 elements (measured 5.9e-4)."""
GRIP_ENERGY_REL = 1e-5
"""dU/dd by central differences (step 1e-5 L) against the drive force (measured 3e-8)."""
GRIP_CONVERGENCE_RATIO = 3.0
"""Successive differences of N_total over 40, 80, 160 elements shrink at least this much (4 for h^2)."""
GRIP_ELEMENT_GRADIENT = 1e-7
"""``_element_rows``' gradients against central differences (step 1e-6) near contact, relative to
the largest (measured 2.1e-9 in theta, 6.5e-10 in the pose)."""
GRIP_BETWEEN_NODES_REL = 5e-4
"""A held small circle's discrete grip at 80 and 160 elements, Richardson-extrapolated at order 2,
against the exact grip: N_total and the drive force (measured +0.003% and +0.0001% for the Model 1
small circle)."""
GRIP_BETWEEN_NODES_L = 2e-4
"""Its contact point at 160 elements (the nodes' forces' centre) against the exact one, in L (measured
1.1e-5 L; at a node, as before the element contact, 7.1e-4 L)."""
GRIP_REVERSIBLE = 1e-4
"""Frictionless pull-out: force at the same displacement forward and back, relative (to the peak)."""

# Regression (issue 5): golden numbers and the converged agreement of the two methods.
GOLDEN_REL = 1e-6
"""Relative drift of a golden number (both sides are deterministic; this leaves room for BLAS and
platform rounding)."""
AGREE_FORCE_REL = 0.05
"""Total normal force, MuJoCo at 160 elements vs the extrapolated analytic grip (issue 5's 5%;
measured +1.13%: 9.216 N against 9.113 N)."""
AGREE_CONTACT_REL = 0.05
"""Contact length per finger, the same comparison (issue 5's 5%; measured +0.05%)."""
AGREE_POSE_L = 1e-3
"""Object position, MuJoCo vs analytic at 160 elements, in L (measured 2e-5 L)."""
AGREE_DRIVE_REL = 0.02
"""Drive force of the grip, MuJoCo vs analytic at 160 elements (measured 0.35%)."""

# Issue 10: the same ideal object whichever way the surfaces are given.
FIT_ORDER_L = 1e-3
"""Contact length and centre of the ideal ellipse from surfaces given in either direction, in L: the
same optimum, reached from other grid starts (the search's own resolution, delta_c = 1e-3 L)."""

# The exact grip of a centred circle (issue 12's construction).
EXACT_GRIP_REL = 1e-9
"""Relative change of its forces when the rod tolerance is halved, and of the free piece's end
moment against -EI / R_c (Brent's method on the arc start to 1e-14 L, spectral pieces to 1e-10)."""
EXACT_GRIP_ENERGY_REL = 1e-7
"""dU/dd against the drive force (issue 12's 1e-7; Richardson central differences, h = 1e-4 L)."""
EXACT_GRIP_GAP_L = 1e-12
"""How far the exact surfaces may come inside the object (round-off of the offset curve), in L."""
EXACT_GRIP_ZERO_FORCE = 1e-8
"""Contact force of the exact grip at preload 0 (the circle touching the load condition), relative
to the load condition's drive force (measured: 2.7e-10 against 42.7)."""
EXACT_GRIP_SHAPE_L = 1e-9
"""Its fingers against the load condition's, in L."""
EXACT_GRIP_KINK = 0.5
"""N's slope over the return stroke may rise by this much more where the contact turns from two
points into an arc than over the next step (a jump of N there would be a missed contact state)."""
EXACT_GRIP_DISCRETE_REL = 0.01
"""The discrete grip's Richardson estimate from 40 and 80 elements against the exact grip
(measured: N 240.37 against 241.58, -0.50%; the energy 11.8933 against 11.8957)."""

# The general exact grip (analytic.exact_grip) against the centred construction.
EXACT_CONTACT_REL = 1e-8
"""Its forces, energy and contact ends against the centred circle's closed construction (issue
12's 1e-8; measured 2.5e-11 on N at the return stroke 0.01 L)."""
EXACT_CONTACT_TOL_REL = 1e-7
"""Relative change of N_total when its free pieces' parts are halved (issue 12's 1e-7)."""
EXACT_PIECE_ABS = 1e-12
"""A spectral free piece's end state (x, y in L, theta, M in EI / L, energy in EI / L) against the
circle of Q = 0, its first integral and a reference at twice the nodes and 32 times the parts
(measured: 1.4e-14 over ten random sets)."""
EXACT_JACOBIAN_REL = 1e-6
"""The compiled system's forward-difference Jacobian against the numpy system's, relative to its
largest entry: both difference residuals that agree to round-off (1e-14 of values up to ~100) over
steps of FD_STEP = 1e-7 (measured: 4.8e-9 on the default study's contact sets)."""
EXACT_TANGENT_REL = 1e-7
"""The exact derivatives of a finger chain (``_System.chain_tangent``: free pieces, points and
corners, with and without sliding friction) against central differences of the numpy chain (step
1e-6 relative: truncation ~1e-12, round-off ~1e-10 of values up to ~100), relative to the largest
entry (measured: 2e-11 to 1.1e-9 on the default study's point and corner contact sets)."""
EXACT_CONTACT_ENERGY_REL = 1e-7
"""dU/dd against its drive force, the object held (issue 12's 1e-7)."""
EXACT_CONTACT_DISCRETE_REL = 2e-4
"""The discrete grip at 80 and 160 elements, Richardson-extrapolated at order 2, against the exact
one on the default circle (measured +0.0019% in N_total, -0.0019% in the drive force, -0.0028% in
the contact length; the 160-element values alone -0.81%, +0.10%, -0.15%)."""
EXACT_POLYGON_DISCRETE_REL = 1e-3
"""The discrete grip at 160 and 320 elements, Richardson-extrapolated at order 2, against the exact
one on fig. 5.8's triangle (issue 12's 0.1%; measured +0.072% in N_total, +0.007% in the drive
force, +0.094% and -0.065% in the contact lengths; the 320-element values alone -0.66%, -0.04%,
+0.27%, +0.25%)."""

# The fingers' out-of-plane response (analytic.out_of_plane, issue 13).
OUT_OF_PLANE_CLOSED_REL = 1e-9
"""A curved strip's z deflection and twist against Castigliano's closed forms (issue 13 asks 1e-4;
the matrix exponentials are exact for constant curvature: measured 1e-13)."""
OUT_OF_PLANE_SYMMETRY = 1e-9
"""Maxwell: the surface compliance matrix's asymmetry relative to its largest entry."""
OUT_OF_PLANE_ARC_NODES_REL = 0.001
"""The object's z displacement at full slip with 4 against 8 friction nodes per arc (measured on the
default study's Model 1 circle: 0.02%)."""
OUT_OF_PLANE_MIRROR = 1e-6
"""Mirror-image fingers of a symmetric grip: their z deflections, twists (opposite) and slip pulls,
relative to the largest (measured 1.3e-13, 1.1e-13; 6% before the fingers' angles were unwrapped)."""
OUT_OF_PLANE_PRESTRESS_SYMMETRY = 1e-7
"""A prestressed finger's surface compliance: asymmetry relative to its largest entry (measured
1e-9 and 2.7e-9, the prestress force from the sampled M' = -Q_n; a sign slip in one prestress term
gives 3.5e-3)."""
OUT_OF_PLANE_FIXED_POINT = 1e-5
"""The feedback's fixed point: the grip's natural moment against -B phi (1 - EI / EI_n) of its own
state at full slip, relative to its largest value (measured 6.5e-7 with FEEDBACK_TOL 1e-7)."""
OUT_OF_PLANE_ORDER = 0.01
"""The rise of the holding force at mu = 0.1 over mu = 0.05 against 4 (second order in the pull;
measured 4.0015: the next term is of fourth order)."""
SIM_OUT_OF_PLANE_HALVING = 3.0
"""MuJoCo's curved strip (R = 30 mm quarter circle, tip z force): its compliance error must shrink
by at least this per halving of the spacing from 40 to 160 elements (measured 3.3 and 3.8: towards
second order)."""
SIM_OUT_OF_PLANE_FINE = 0.025
"""Its error at 160 elements (0.29 mm spacing) against the analytic strip (measured 1.7%)."""
SIM_PULL_MIRROR = 1e-6
"""The symmetric grip's two fingers' z displacement during the z pull, against each other over the
largest (measured 1.3e-11 and 9.3e-12 at mu 0.25 and 0.5)."""
SIM_HELD_EXTRAPOLATED = 2e-3
"""MuJoCo's strip held bent (2 mm wide, a half circle of R = 30 mm, mid-span z force), its z
displacement extrapolated (second order) from 40 and 80 elements against the analytic strip with
the prestress (measured 3.6e-4; the same arc curved at rest is 9.7% more compliant)."""
SIM_HELD_PROFILE = 0.015
"""Its z displacement along the strip at 80 elements against the analytic one, over the load
point's (measured 0.86%)."""
SIM_HELD_TWIST_PROFILE = 0.015
"""Its edges' twist along the strip at 80 elements (each twist joint's turn under the load) against
the analytic phi, over the analytic peak twist (measured 0.98% held bent, 1.08% for the finger at its
load condition; 3.8%, 4.1% at 40 and 0.25%, 0.28% at 160 elements: second order)."""
SIM_HELD_SHAPE = 5e-4
"""Its vertices' distance from the arc after bending, over the radius, at 80 elements (measured 1.9e-4)."""

AXIS_CIRCLE_L = 1e-9
"""The axis circle's radius against the least distance to the contact surface sampled 1e-6 L apart
around its closest point (the sampling leaves ~1e-12 L), in L."""

PULLOUT_CURVATURE_REL = 1e-9
"""The exact pull-out's first frictionless step against the exact grip it starts from (the same
Newton solve, restarted), relative."""

RENDER_SCALE_REL = 0.04
"""The clip camera's scale (``sim.render.metres_per_pixel``) against the fingers' span in the
picture at 320 x 180 pixels (0.74 mm a pixel): a pixel at each end and the rod's drawn end caps
(measured +2.3%)."""
DESIGN_PLACEMENT_L = 1e-4
"""Object 2 placed by the design search against the fit of the same ideal object (centre, in L):
both maximise the contact of a circle that touches the unloaded fingers (measured: 2.2e-5 L)."""
DESIGN_KNOWN_ANSWER_REL = 0.01
"""A known answer of the design search: the design found holds a default gripper's ideal object
with at least the original's contact length less this (issue 16)."""

# Cable fingers (issue 17): the second discretisation, on mujoco 3.17's cable plugin.
CABLE_SHAPE_L = 5e-3
"""The cable load condition against the analytic bend line at 40 segments, in L (measured 4.18e-4 L
on the Model 2 gripper of tests/test_cable.py; the issue's bound)."""
CABLE_CONVERGENCE_ORDER = 1.9
"""Least observed order of the cable load condition's centreline error between successive
resolutions over 10-160 segments (measured 1.994-2.005: a chain of straight bodies with joints at
the cell centres is second order, like the flex rod)."""
CABLE_FLEX_FORCE_REL = 0.01
"""The cable fingers' N_total against the flex fingers' at the same resolution, relative (measured
-0.50% at 40, -0.15% at 80 on the default circle: two discretisations of the same rod that share
their cell layout, their differences falling with h)."""
CABLE_FLEX_CONTACT_REL = 0.005
"""The same for the contact length (measured -0.36%, -0.07%)."""
CABLE_EXACT_FORCE_REL = 0.05
"""The cable fingers' N_total at 80 segments against the exact grip (measured +3.90%: the
discretisation error that the flex fingers share, +4.05%)."""
CABLE_EXACT_CONTACT_REL = 0.01
"""The same for the contact length (measured +0.56%)."""
