"""dartpy itself, imported once for the package with its stdout chatter suppressed."""

from locoframe.quiet import quiet_stdout, silence_stdout_at_exit

with quiet_stdout():  # dartpy's bundled Bullet prints "pybullet build time" on stdout
    import dartpy
silence_stdout_at_exit()

__all__ = ["dartpy"]
