"""Public entry points for the wheelset: receptances and Green's functions of any wheelset."""

from __future__ import annotations

import numpy as np

from .._validate import choice, non_negative, positive
from .base import LOADS, NO_MODES, Wheelset
from .ema import ema_fit
from .modal import WheelsetGreensFunctions

__all__ = ["wheelset_greens_functions", "wheelset_receptance"]

SOURCES = ("model", "ema")


def wheelset_receptance(
    ws: Wheelset, freq_hz, *, speed: float = 0.0, load: str = "contact"
) -> np.ndarray:
    """Receptance at the contact point, ``Q^W`` (load ``"contact"``) or ``Q^O`` (``"axle"``).

    The same as ``ws.receptance(freq_hz, speed=speed, load=load)``
    (:meth:`Wheelset.receptance`): m/N, positive downwards, ``exp(+i omega t)``, the shape of
    ``freq_hz`` (Hz, non-zero and finite), the rigid part ``-1/(m_w omega^2)`` included; ``speed``
    in m/s (the wheelset rotates at ``speed/R``).
    """
    return _wheelset(ws).receptance(freq_hz, speed=speed, load=load)


def wheelset_greens_functions(
    ws: Wheelset, *, speed: float = 0.0, source: str = "model", f_max_hz: float = 4000.0
) -> WheelsetGreensFunctions:
    """Compute the Green's functions ``G^W``, ``G^O`` of Eqs. (4), (6) at train ``speed``.

    Parameters
    ----------
    ws : Wheelset
        Any wheelset.
    speed : float
        Train speed, m/s (0: not rotating).
    source : {"model", "ema"}
        ``"model"``: the modes of the wheelset itself (:meth:`Wheelset.modal_parameters`; for
        the flexible wheelset, the poles of its reduced model).  ``"ema"``: the paper's route
        (:func:`~wheelrail.wheelset.ema.ema_fit`), identifying the modes from the receptance
        computed on the paper's grid and the participation factors from Eq. (5).
    f_max_hz : float
        Upper end of the modal band, Hz.

    Returns
    -------
    WheelsetGreensFunctions
        ``.contact(t)``, ``.axle(t)`` in m/(N s), including the rigid part ``+t/m_w``;
        ``.contact_residual`` / ``.axle_residual`` hold the quasi-static compliance of the modes
        above ``f_max_hz`` (zero for a finite table of modes).
    """
    ws = _wheelset(ws)
    speed = non_negative("speed", speed, "m/s")
    f_max = positive("f_max_hz", f_max_hz, "Hz")
    source = choice("source", source, SOURCES)
    parts = []
    for load in LOADS:  # the arguments are checked: the protocol's own methods take them
        table = ws._modal_parameters(speed, load, f_max)
        if source == "model":
            residual = float(ws._residual(speed, load, f_max))
        elif len(table) == 0:
            # nothing to identify: the receptance is the rigid body's
            table, residual = NO_MODES, 0.0
        else:
            fit = ema_fit(ws, speed=speed, load=load, f_max_hz=f_max)
            table, residual = fit.modes, fit.residual
        parts.append((table, residual))
    (contact, u_contact), (axle, u_axle) = parts
    return WheelsetGreensFunctions(ws.half_mass, contact, axle, speed, u_contact, u_axle)


def _wheelset(ws) -> Wheelset:
    if not isinstance(ws, Wheelset):
        raise ValueError(
            f"ws must be a wheelrail.Wheelset (e.g. Wheelset.paper()), got {type(ws).__name__}"
        )
    return ws
