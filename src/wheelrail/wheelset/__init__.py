"""The wheelset (paper Section 2.2, MODEL.md section 2): receptances and Green's functions.

Public surface: :class:`Wheelset` (rigid, table of modes, measured or flexible FE),
:func:`wheelset_receptance` (``Q^W``, ``Q^O``) and :func:`wheelset_greens_functions`
(``G^W``, ``G^O`` of Eqs. 4 and 6); :class:`FlexibleWheelset` and :class:`WheelsetGeometry` for a
custom FE wheelset (``Wheelset.flexible(geometry=WheelsetGeometry(...))``).  The modal algebra
of Eqs. (2)-(6) lives in :mod:`.modal`, the EMA identification in :mod:`.ema`, measured-FRF
input in :mod:`.measured`.
"""

from .ema import PoleEstimate, ReconstructionError, identify_modes, identify_poles
from .flexible import FlexibleWheelset
from .geometry import WheelsetGeometry
from .measured import MeasuredReceptance, read_frf
from .modal import ModeTable, WheelsetGreensFunctions
from .model import EmaFit, Wheelset, ema_fit, wheelset_greens_functions, wheelset_receptance

__all__ = [
    "EmaFit",
    "FlexibleWheelset",
    "MeasuredReceptance",
    "ModeTable",
    "PoleEstimate",
    "ReconstructionError",
    "Wheelset",
    "WheelsetGeometry",
    "WheelsetGreensFunctions",
    "ema_fit",
    "identify_modes",
    "identify_poles",
    "read_frf",
    "wheelset_greens_functions",
    "wheelset_receptance",
]
