"""The wheelset (paper Section 2.2): receptances and Green's functions of any kind of wheelset.

Public surface: :class:`Wheelset`, the protocol every kind implements, with its constructors
``Wheelset.paper()``, ``.flexible(...)``, ``.rigid(...)``, ``.from_modes(...)`` and
``.from_measured(...)``; the kinds :class:`RigidWheelset`, :class:`ModalWheelset` and
:class:`FlexibleWheelset` (the rotating FE model, shaped by a :class:`WheelsetGeometry`, with
its :class:`Mesh`, the :class:`ReducedOrder` matrices of each circumferential order, the
:class:`PoleSet` s they give in rotation and the Table 2 :class:`ResonancePair` s);
:func:`wheelset_receptance` (``Q^W``, ``Q^O``) and :func:`wheelset_greens_functions`, which
returns :class:`WheelsetGreensFunctions` (``G^W``, ``G^O`` of Eqs. 4 and 6) built from
:class:`ModeTable` s (Eq. 2).  The paper's identification route is :func:`ema_fit`
(:func:`identify_poles`, :func:`identify_modes`, checked by :func:`reconstruction_error`);
measured FRFs are read by :func:`read_frf`.
"""

from .api import wheelset_greens_functions, wheelset_receptance
from .base import ModalWheelset, RigidWheelset, Wheelset
from .ema import (
    EmaFit,
    PoleEstimate,
    ReconstructionError,
    ema_fit,
    identify_modes,
    identify_poles,
    reconstruction_error,
)
from .flexible import FlexibleWheelset, ResonancePair
from .geometry import WheelsetGeometry
from .measured import MeasuredReceptance, read_frf
from .mesh import Mesh
from .modal import ModeTable, WheelsetGreensFunctions
from .rotating import PoleSet, ReducedOrder

__all__ = [
    "EmaFit",
    "FlexibleWheelset",
    "MeasuredReceptance",
    "Mesh",
    "ModalWheelset",
    "ModeTable",
    "PoleEstimate",
    "PoleSet",
    "ReconstructionError",
    "ReducedOrder",
    "ResonancePair",
    "RigidWheelset",
    "Wheelset",
    "WheelsetGeometry",
    "WheelsetGreensFunctions",
    "ema_fit",
    "identify_modes",
    "identify_poles",
    "read_frf",
    "reconstruction_error",
    "wheelset_greens_functions",
    "wheelset_receptance",
]
