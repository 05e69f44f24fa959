"""An engine plugin whose import never finishes: it touches the file named by
``LOCOFRAME_FIXTURE_SLEEPING`` (if set), then sleeps for an hour."""

import os
import time
from pathlib import Path

if os.environ.get("LOCOFRAME_FIXTURE_SLEEPING"):
    Path(os.environ["LOCOFRAME_FIXTURE_SLEEPING"]).touch()
time.sleep(3600)
