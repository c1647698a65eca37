"""dynbal: Dynamic Balance Matrices for humanoid robots in multi-contact.

The numerical core is the C++ library dbm; this package exposes it with numpy arrays in and out.
"""

from . import feet, heatmap, robots, scenes, standing, table1  # noqa: F401  (default soles, Fig. 4, the robot's files, section 5's scenes, the standing humanoid, Table 1)
from ._dynbal import *  # noqa: F403  (the bound C++ API, typed in _dynbal.pyi)

__version__ = "0.1.0"
