"""Where the robot descriptions shipped with dynbal live."""
import os

from . import _dynbal

_RELATIVE = os.path.join("robots", "humanoid.urdf")


def humanoid_urdf_path() -> str:
    """Path of the built-in humanoid's URDF.

    Looks at $DBM_HUMANOID_URDF, then the ``data`` folder installed inside the dynbal package, then
    the C++ library's own search (share/dbm of its install prefix, then the source tree).
    """
    explicit = os.environ.get("DBM_HUMANOID_URDF")
    if explicit:
        if not os.path.isfile(explicit):
            raise ValueError(f"DBM_HUMANOID_URDF is set to '{explicit}', which is not a file")
        return explicit
    packaged = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data", _RELATIVE)
    if os.path.isfile(packaged):
        return packaged
    return _dynbal._humanoid_urdf_path_from_library()
