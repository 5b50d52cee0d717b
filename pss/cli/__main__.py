"""``python -m pss.cli``: the same as the ``pss`` command."""

import sys

from . import main

sys.exit(main())
