"""Its import fails: a dependency that is not installed."""

import locoframe_fixture_no_such_engine  # noqa: F401
