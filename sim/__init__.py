"""leafgrip.sim: the gripper simulated in MuJoCo (>= 4.0) with elastic rod fingers and the object,
built on the types of ``analytic`` (GripperConfig, Finger, Ellipse, Polygon)."""
