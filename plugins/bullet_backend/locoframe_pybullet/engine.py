"""PyBullet itself, imported once for the package with its build banner kept off stdout."""

from locoframe.quiet import quiet_stdout, silence_stdout_at_exit

with quiet_stdout():
    import pybullet as p
silence_stdout_at_exit()

__all__ = ["p"]
