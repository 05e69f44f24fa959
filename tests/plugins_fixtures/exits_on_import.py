"""Its import ends the program, as far as it can: ``sys.exit(3)``."""

import sys

sys.exit(3)
