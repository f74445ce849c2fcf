"""freeswing: workspaces of robot arms after a free-swinging joint failure.

If one joint of a serial arm loses its actuator torque and swings freely under gravity, what can
the arm still reach, and in which configurations? (English & Maciejewski, "Robotic Workspaces
after a Free-Swinging Failure".) This package is a thin layer over the Rust library of the same
name: every computation is the library's, results come back as NumPy arrays and plain Python
objects, and bad input raises ``ValueError`` with the library's message.

>>> import freeswing
>>> arm = freeswing.load("paper-planar")
>>> arm.dof
3
>>> arm.failure(2).solve([0.41, -1.01])["n_stable"]
2
"""

from ._freeswing import (
    Arm,
    Failure,
    __version__,
    embedded_arms,
    load,
    locate,
    merge,
    read_targets,
)

__all__ = [
    "Arm",
    "Failure",
    "__version__",
    "embedded_arms",
    "load",
    "locate",
    "merge",
    "read_targets",
]
