"""dynbal: Dynamic Balance Matrices for humanoid robots in multi-contact.

The numerical core is the C++ library dbm; this package exposes it with numpy arrays in and out.
"""
from ._dynbal import *  # noqa: F401,F403  (the bound C++ API; see _dynbal.pyi)
from . import _dynbal
from . import feet, heatmap, robots, scenes, table1  # noqa: F401  (default soles, Fig. 4, the robot's files, section 5, Table 1)

__version__ = "0.1.0"
__all__ = [name for name in dir(_dynbal) if not name.startswith("_")]
