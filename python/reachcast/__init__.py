"""reachcast: learn how people reach from recorded motion and predict reaching motions.

Conventions (README.md, "Python"): a motion is a float array (N, 23), one row per frame, the
columns in dof_names() order (metres and radians); joint centres are (N, 6, 3) in point_names()
order; the palm frame is positions (N, 3) and unit quaternions (N, 4) as (w, x, y, z). Recordings,
scenes, weights and folders are given as objects or paths. Invalid input raises ValueError, a
missing file FileNotFoundError, both with the command line's message.
"""

import numpy  # noqa: F401  (every array in and out is a numpy array)

from . import _reachcast
from ._reachcast import *  # noqa: F401,F403

__version__ = _reachcast.__version__
__all__ = [name for name in dir(_reachcast) if not name.startswith("_")]
