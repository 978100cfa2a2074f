"""Entry point for ``python -m hri_sim``."""

import sys

from hri_sim.cli import main

sys.exit(main())
