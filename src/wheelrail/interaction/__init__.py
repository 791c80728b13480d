"""Wheel-rail interaction: the prepared system and its two solvers (paper Section 2.3, Appendix).

:class:`System` (:mod:`.system`) holds everything a run of a :class:`~wheelrail.Scenario` needs,
built once with progress reported as :class:`Stage` s (:mod:`.progress`); :func:`simulate`
(:mod:`.simulate`) steps it through time and :func:`steady_state` (:mod:`.steady`) finds the
periodic steady state by Fourier series.  :mod:`.contact` holds the Hertz law and the per-step
contact solve, :mod:`.kernels` the discrete convolution weights and the wheel's exact modal
recursion, :mod:`.convolution` the online FFT evaluation of the rail history and the Numba step.
"""

from .contact import hertz_compression, hertz_constant, hertz_stiffness
from .progress import Stage
from .simulate import simulate
from .steady import solve_harmonics, steady_state
from .system import System

__all__ = ["Stage", "System", "hertz_compression", "hertz_constant", "hertz_stiffness",
           "simulate", "solve_harmonics", "steady_state"]
