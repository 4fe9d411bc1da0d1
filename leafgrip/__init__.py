"""leafgrip: design and validation of compliant grippers whose two fingers are leaf springs.

- ``leafgrip.analytic`` (numpy, scipy): bend lines, ideal objects, the grip condition and its
  predicted contact length and holding forces; the catalogue of strips, elements and the default
  gripper.
- ``leafgrip.sim`` (MuJoCo >= 4.0): the same gripper with elastic rod fingers and the object.
- ``leafgrip.validation``: studies comparing the two, their metrics and reports.
- ``leafgrip.cli``: the ``leafgrip`` command.

Layers: analytic <- sim <- validation <- cli; nothing imports upwards (tests/test_layers.py).
"""

__version__ = "0.2.0"
