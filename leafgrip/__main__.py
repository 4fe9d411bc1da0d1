"""``python -m leafgrip``: the ``leafgrip`` command."""

import sys

from .cli import main

sys.exit(main())
