"""The infinite periodically supported track (paper Section 2.1).

Public surface: the parameters :class:`Rail`, :class:`Pad` (with a measured :class:`PadTable`),
:class:`Sleeper`, :class:`Ballast` and :class:`Track`;
:func:`track_receptance` (stationary and moving-load receptances) and
:func:`rail_greens_function`, which returns a :class:`RailGreensFunction` (the time-domain moving
Green's function ``G^R``), computed with the wavenumber :class:`Quadrature` and keyed by
:func:`rail_table_key`.
"""

from .api import RailGreensFunction, rail_greens_function, rail_table_key, track_receptance
from .moving import Quadrature
from .params import Ballast, Pad, PadTable, Rail, Sleeper, Track

__all__ = [
    "Ballast",
    "Pad",
    "PadTable",
    "Quadrature",
    "Rail",
    "RailGreensFunction",
    "Sleeper",
    "Track",
    "rail_greens_function",
    "rail_table_key",
    "track_receptance",
]
