"""The two scenes of the paper's section 5, for the built-in humanoid.

``ramp()`` is section 5.1 (climbing a 45-degree ramp with handlebars, as scripted phases) and
``slope(patch_mu=0.2)`` section 5.2 (walking sideways on a 45-degree slope, hands on a ledge with a
low-friction patch, as a limb cycle). Each returns a :class:`Scene` (``world``, ``start`` as a list
of ContactTarget, ``cycle``, ``phases``, ``plan(model)``); the dimensions are documented in
include/dbm/planning/scenes.hpp and in the scenes' ``description``.
"""
from typing import Optional

from . import _dynbal
from ._dynbal import Scene  # noqa: F401  (re-exported: the type of both scenes)


def _humanoid(model: Optional[_dynbal.Model]) -> _dynbal.Model:
    return model if model is not None else _dynbal.Model.humanoid()


def ramp(model: Optional[_dynbal.Model] = None) -> Scene:
    """Section 5.1: ground, a 45-degree ramp, a top and handlebars; the paper's phases."""
    return _dynbal.ramp_scene(_humanoid(model))


def slope(patch_mu: float = 0.2, model: Optional[_dynbal.Model] = None) -> Scene:
    """Section 5.2: a 45-degree slope (mu 0.8), a ledge (mu 0.8) with a strip named "patch" of
    friction ``patch_mu``; the cycle right hand, left hand, right foot, left foot to the right."""
    return _dynbal.slope_scene(_humanoid(model), patch_mu)
