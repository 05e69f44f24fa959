"""The shared backend conformance suite, run on DART."""

from locoframe.testing.conformance import BackendConformance


class TestDartConformance(BackendConformance):
    """DART passes every check with the shared tolerances."""

    backend_name = "dart"
