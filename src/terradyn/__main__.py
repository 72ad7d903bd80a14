"""``python -m terradyn``."""

import sys

from terradyn.cli.main import entry_point

sys.exit(entry_point())
