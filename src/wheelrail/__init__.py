"""wheelrail: dynamic wheel-rail forces at high speed with time-domain moving Green's functions.

Implements the models of Zhang, Cheng, Sheng & Thompson, *Dynamic wheel-rail interaction at high
speed based on time-domain moving Green's functions*: the infinite periodically supported
Timoshenko rail (:mod:`wheelrail.track`: receptances and the moving Green's function ``G^R``) and
the flexible rotating wheelset (:mod:`wheelrail.wheelset`: receptances ``Q^W``, ``Q^O`` and the
Green's functions of Eqs. 4 and 6).  The paper's parameters and constants are in
:mod:`wheelrail.paper`.
"""

from . import paper
from ._version import __version__
from .excitation import (
    Excitation,
    HarmonicRoughness,
    Indentation,
    Polygonisation,
    ProfileRoughness,
    RandomRoughness,
    Smooth,
    WheelFlat,
)
from .interaction import hertz_compression, hertz_constant, hertz_stiffness, simulate, steady_state
from .post.characteristic import characteristic_frequencies
from .post.spectrum import force_spectrum, spectrum_db
from .scenario import Axle, Scenario
from .scenario_file import load_scenario
from .track import RailGreensFunction, rail_greens_function, track_receptance
from .track.params import Ballast, Pad, PadTable, Rail, Sleeper, Track
from .wheelset import Wheelset, wheelset_greens_functions, wheelset_receptance

__all__ = [
    "__version__",
    "Axle",
    "Ballast",
    "characteristic_frequencies",
    "Excitation",
    "force_spectrum",
    "HarmonicRoughness",
    "hertz_compression",
    "hertz_constant",
    "hertz_stiffness",
    "Indentation",
    "load_scenario",
    "Pad",
    "PadTable",
    "paper",
    "Polygonisation",
    "ProfileRoughness",
    "Rail",
    "rail_greens_function",
    "RailGreensFunction",
    "RandomRoughness",
    "Scenario",
    "simulate",
    "Sleeper",
    "Smooth",
    "spectrum_db",
    "steady_state",
    "Track",
    "track_receptance",
    "WheelFlat",
    "Wheelset",
    "wheelset_greens_functions",
    "wheelset_receptance",
]
