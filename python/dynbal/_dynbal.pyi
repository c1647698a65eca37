"""Type stubs of the C++ extension module (one section per library module)."""
from typing import Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

ArrayLike = npt.ArrayLike
NDArray = npt.NDArray[np.float64]

# --- geometry ---

# --- dynamics ---

# --- qp ---

# --- feasibility ---
