"""MuJoCo simulation of the paper's section 5 scenarios with the WholeBodyController in the loop.

Needs the ``sim`` extra (``pip install dynbal[sim]``, i.e. ``mujoco``). Modules:

- :mod:`dynbal.sim.mjcf`: the MuJoCo model generated from a dynbal ``Model`` (and a scene's surfaces),
  the state conversions between MuJoCo's and dynbal's conventions, and the contact settings.
- :mod:`dynbal.sim.loop`: the closed loop (MuJoCo steps, the controller's torques applied every tick)
  and the measurements taken from MuJoCo's state (slides, CoPs, torques, contact wrenches).
- :mod:`dynbal.sim.scenario`: ``dynbal scenario slope|ramp``: a whole scenario, its outputs and report.
"""
