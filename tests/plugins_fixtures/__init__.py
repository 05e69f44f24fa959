"""Plugins for the registry tests (tests/test_registry.py), one module per way to be broken.

``dists/`` holds three fake installed distributions (``*.dist-info`` with ``entry_points.txt``)
whose entry points name these modules as ``plugins_fixtures.<module>``: put ``dists/`` and
``tests/`` on the path (``PYTHONPATH`` for the command line) and locoframe finds them through
real entry points. This package itself implements no hook (one entry point names it by mistake).
"""
