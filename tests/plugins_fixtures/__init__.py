"""Plugins for the registry tests (tests/test_registry.py), one module per way to be broken.

``dists/`` holds three fake installed distributions (``*.dist-info`` with ``entry_points.txt``)
whose entry points name these modules as ``plugins_fixtures.<module>``: put ``dists/`` and
``tests/`` on the path (``PYTHONPATH`` for the command line) and locoframe finds them through
real entry points. This package itself implements no hook (one entry point names it by mistake).

``hostile_dists/`` and ``sleepy_dists/`` (tests/test_untrusted_plugins.py) hold plugins that try
to take the program down: one exits and one raises KeyboardInterrupt at import; an engine plugin
(entry point ``backends.fixture_sleepy``) never finishes its import. Each folder is put on the path
only by the tests that want it.
"""
