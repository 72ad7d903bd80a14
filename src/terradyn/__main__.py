"""``python -m terradyn``."""

import sys

from terradyn.cli.main import main

sys.exit(main())
