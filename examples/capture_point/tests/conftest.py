"""Make the example importable in place for its unit test (the other tests install it)."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
