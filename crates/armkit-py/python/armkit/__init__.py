"""armkit for Python: robot models, kinematics, dynamics, inverse kinematics, collision
checking, motion planning, trajectories and hand-eye calibration, in pinocchio's habits
(``Model`` / ``Data``, ``rnea(model, data, q, v, a)``).

Units are SI and radians; a pose ``a_t_b`` is the 4x4 homogeneous transform of frame ``b`` in
frame ``a`` (row-major float64 numpy array); 6-D vectors and Jacobian rows are linear first,
then angular. Every function of one configuration ``q`` of shape ``(nq,)`` also takes a batch
``(N, nq)`` and returns the results stacked along a first axis of length ``N``, computed with
the GIL released on ``threads=`` worker threads.

Errors: ``armkit.Error`` is the base of ``InputError`` (also a ``ValueError``: shapes,
lengths, NaN, unknown names), ``ModelError``, ``PlanningError``, ``TrajectoryError`` and
``CalibrationError``. Arrays of integers or float32 are converted to float64; booleans,
complex numbers, strings and objects raise ``TypeError``.
"""

from ._armkit import *  # noqa: F401,F403
from ._armkit import __all__ as _native_all

__all__ = list(_native_all)
