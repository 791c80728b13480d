"""Modal representation of a wheelset receptance and its Green's functions (paper Eqs. 2-6).

The elastic part of a driving-point receptance is a sum of damped single-degree-of-freedom terms
(Eq. 2),

    Q_2(Omega) = sum_s A_s / (Omega_s^2 + 2 i zeta_s Omega_s Omega - Omega^2),

with ``exp(+i Omega t)`` time dependence, ``Omega_s = 2 pi f_s`` and real participation factors
``A_s`` (m/(N s^2)).  Its inverse Fourier transform is the closed form of Eq. (3),

    G_2(t) = sum_s A_s / Omega_ds * exp(-zeta_s Omega_s t) sin(Omega_ds t),   t >= 0,
    Omega_ds = Omega_s sqrt(1 - zeta_s^2),

and the full Green's function adds the rigid-body part of the half wheelset of mass ``m_w``:
``G(t) = t/m_w + G_2(t)`` for ``t >= 0`` and 0 before (Eqs. 4 and 6).  **Sign:** Eq. (4) of the
paper prints ``-t/m_W``; the text above it (``G_1^W = t/m_w``) and Eq. (6) have ``+t/m_w``, which is
the inverse transform of the rigid receptance ``-1/(m_w Omega^2)`` and is what this module uses
(the minus sign of the contact force belongs to Eq. (8), not to the Green's function).

Eq. (5) gives the participation factors from the imaginary part of the receptance at the
resonances; :func:`fit_participation_factors` is the least-squares alternative for receptances
known only on a grid (measured data).  :func:`greens_function` also returns the first and second
time integrals of ``G`` in closed form, which a time stepper with piecewise-linear forces needs
for its convolution weights.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from .._validate import choice, finite_array, integer, positive


@dataclass(frozen=True, eq=False)
class ModeTable:
    """Modes of the elastic part of one receptance, Eq. (2) form.

    Parameters
    ----------
    f_hz : array_like
        Resonance frequencies ``f_s = Omega_s/(2 pi)``, Hz, each > 0.
    zeta : array_like
        Damping ratios, each in (0, 1).
    A : array_like
        Participation factors, m/(N s^2); finite (any sign).

    Notes
    -----
    The arrays are copied and made read-only, so a table never changes after construction.
    """

    f_hz: np.ndarray
    zeta: np.ndarray
    A: np.ndarray

    def __post_init__(self):
        """Check the three arrays and store them as read-only float arrays of one length."""
        arrays = {}
        for name in ("f_hz", "zeta", "A"):
            arr = np.array(getattr(self, name), dtype=float).reshape(-1)
            arr.flags.writeable = False
            arrays[name] = arr
        if not (arrays["f_hz"].size == arrays["zeta"].size == arrays["A"].size):
            raise ValueError(
                "ModeTable: f_hz, zeta and A must have the same length, got "
                f"{arrays['f_hz'].size}, {arrays['zeta'].size}, {arrays['A'].size}"
            )
        f, z, a = arrays["f_hz"], arrays["zeta"], arrays["A"]
        if not np.all(np.isfinite(f) & (f > 0)):
            raise ValueError(f"ModeTable.f_hz must be finite and > 0 (Hz), got {f[~(f > 0)]!r}")
        if not np.all(np.isfinite(z) & (z > 0) & (z < 1)):
            raise ValueError(f"ModeTable.zeta must lie in (0, 1), got {z!r}")
        if not np.all(np.isfinite(a)):
            raise ValueError("ModeTable.A must contain only finite numbers (m/(N s^2))")
        for name, arr in arrays.items():
            object.__setattr__(self, name, arr)

    @classmethod
    def from_rows(cls, rows: Iterable[tuple[float, float, float]]) -> ModeTable:
        """Build a table from ``(f_hz, zeta, A)`` rows (an empty iterable gives no modes)."""
        table = [tuple(r) for r in rows]
        if any(len(r) != 3 for r in table):
            raise ValueError("ModeTable rows must be (f_hz, zeta, A) triples")
        if not table:
            return cls(np.empty(0), np.empty(0), np.empty(0))
        f, z, a = (np.array(column, dtype=float) for column in zip(*table, strict=True))
        return cls(f, z, a)

    def rows(self) -> list[tuple[float, float, float]]:
        """Return the table as a list of ``(f_hz, zeta, A)`` tuples."""
        rows = zip(self.f_hz, self.zeta, self.A, strict=True)
        return [(float(f), float(z), float(a)) for f, z, a in rows]

    def __len__(self) -> int:
        """Return the number of modes."""
        return int(self.f_hz.size)

    def __iter__(self):
        """Iterate over ``(f_hz, zeta, A)`` rows, so a table unpacks like a list of modes."""
        return iter(self.rows())

    def __repr__(self) -> str:
        """Show the number of modes and their frequency range."""
        if not len(self):
            return "ModeTable(no modes)"
        return f"ModeTable({len(self)} modes, {self.f_hz.min():.6g}-{self.f_hz.max():.6g} Hz)"

    @property
    def omega(self) -> np.ndarray:
        """Resonance angular frequencies ``Omega_s``, rad/s."""
        return 2.0 * np.pi * self.f_hz

    def receptance(self, freq_hz) -> np.ndarray:
        """Return the elastic receptance ``Q_2`` of Eq. (2), m/N, at ``freq_hz``.

        ``freq_hz`` (Hz) may have any shape and be negative; the result has its shape.
        """
        om = 2.0 * np.pi * finite_array("freq_hz", freq_hz, "Hz")[..., None]
        ws = self.omega
        return np.sum(self.A / (ws**2 + 2j * self.zeta * ws * om - om**2), axis=-1)

    def greens_function(self, t, order: int = 0) -> np.ndarray:
        """Elastic Green's function ``G_2`` of Eq. (3) or its time integrals, zero for ``t < 0``.

        Parameters
        ----------
        t : array_like
            Time after the unit impulse, s.
        order : {0, 1, 2}
            0: ``G_2(t)`` in m/(N s); 1: ``int_0^t G_2`` in m/N; 2: ``int_0^t int_0^u G_2`` in
            m s/N.

        Notes
        -----
        With ``lambda = -zeta Omega + i Omega_d`` each mode is ``(A/Omega_d) Im exp(lambda t)``,
        so the integrals are ``Im (exp(lambda t) - 1)/lambda`` and
        ``Im (exp(lambda t) - 1 - lambda t)/lambda^2`` times ``A/Omega_d``; ``expm1`` keeps them
        accurate for ``|lambda t| << 1``.
        """
        integer("order", order, 0, 2)
        t = finite_array("t", t, "s")
        tt = np.maximum(t, 0.0)[..., None]
        wd = self.omega * np.sqrt(1.0 - self.zeta**2)
        lam = -self.zeta * self.omega + 1j * wd
        if order == 0:
            terms = np.exp(lam * tt)
        elif order == 1:
            terms = np.expm1(lam * tt) / lam
        else:
            terms = (np.expm1(lam * tt) - lam * tt) / lam**2
        out = np.sum((self.A / wd) * terms.imag, axis=-1)
        return np.where(t >= 0.0, out, 0.0)


def rigid_receptance(half_mass: float, freq_hz) -> np.ndarray:
    """Rigid-body receptance ``Q_1 = -1/(m_w Omega^2)`` of a half wheelset, m/N.

    ``half_mass`` is ``m_w`` (kg); ``freq_hz`` must not contain 0 (the rigid body has no static
    stiffness).
    """
    m = positive("half_mass", half_mass, "kg")
    om = 2.0 * np.pi * finite_array("freq_hz", freq_hz, "Hz")
    if np.any(om == 0.0):
        raise ValueError("freq_hz must not contain 0: a free rigid body has no static receptance")
    return -1.0 / (m * om**2) + 0j


def greens_function(half_mass: float, modes: ModeTable, t, order: int = 0) -> np.ndarray:
    """Full wheelset Green's function of Eq. (4)/(6), ``t/m_w + G_2(t)``, or its time integrals.

    Parameters
    ----------
    half_mass : float
        ``m_w``, half the wheelset mass, kg.
    modes : ModeTable
        Elastic modes of the load path (contact: ``A_s``; axle box: ``B_s``).
    t : array_like
        Time, s; the result is 0 for ``t < 0``.
    order : {0, 1, 2}
        0: ``G`` in m/(N s) (``+t/m_w`` rigid part, see the module docstring on the sign);
        1: ``int_0^t G`` (m/N); 2: the double integral (m s/N).
    """
    m = positive("half_mass", half_mass, "kg")
    elastic = modes.greens_function(t, order)  # checks t and order
    tp = np.maximum(np.asarray(t, dtype=float), 0.0)
    # t/m, t^2/(2m), t^3/(6m): the rigid part and its integrals.
    rigid = tp ** (order + 1) / (m * (1, 2, 6)[order])
    return rigid + elastic


def participation_factors(f_hz, zeta, im_q2_at_resonances) -> np.ndarray:
    """Participation factors ``A_s`` from Eq. (5).

    Solves ``sum_s -2 zeta_s Omega_s Omega_r A_s / ((Omega_s^2 - Omega_r^2)^2
    + (2 zeta_s Omega_s Omega_r)^2) = Im Q_2(Omega_r)`` for ``r = 1..R``.

    Parameters
    ----------
    f_hz, zeta : array_like
        Resonance frequencies (Hz) and damping ratios of the ``R`` modes.
    im_q2_at_resonances : array_like
        ``Im Q_2`` (m/N) evaluated exactly at each ``f_hz``.  For lightly damped modes the peak is
        a fraction of a hertz wide, so interpolating a gridded receptance here is not accurate;
        evaluate the model at the resonances, or use :func:`fit_participation_factors`.

    Returns
    -------
    ndarray
        ``A_s``, m/(N s^2).
    """
    ws = 2.0 * np.pi * np.asarray(f_hz, dtype=float)
    z = np.asarray(zeta, dtype=float)
    b = np.asarray(im_q2_at_resonances, dtype=float)
    wr = ws[:, None]
    c = 2.0 * z * ws * wr
    matrix = -c / ((ws**2 - wr**2) ** 2 + c**2)
    return np.linalg.solve(matrix, b)


def fit_participation_factors(f_hz, zeta, freq_hz, q2, *, upper_residual: bool = True):
    """Least-squares participation factors fitted to a complex elastic receptance.

    Fits real ``A_s`` so that Eq. (2) matches ``q2`` (real and imaginary parts together) on the
    grid ``freq_hz``.  With ``upper_residual`` a real constant is fitted alongside and then
    discarded: it stands for the quasi-static compliance of modes above the band, which Eq. (2)
    cannot represent and which would otherwise bias the ``A_s`` of the highest modes.

    Parameters
    ----------
    f_hz, zeta : array_like
        Resonance frequencies (Hz) and damping ratios.
    freq_hz : array_like
        Frequencies of the data, Hz.
    q2 : array_like
        Elastic receptance (rigid part removed), m/N, complex.

    Returns
    -------
    ndarray
        ``A_s``, m/(N s^2).
    """
    basis = ModeTable(f_hz, zeta, np.ones(np.size(f_hz)))
    om = 2.0 * np.pi * np.asarray(freq_hz, dtype=float)[:, None]
    ws = basis.omega
    cols = 1.0 / (ws**2 + 2j * basis.zeta * ws * om - om**2)
    if upper_residual:
        cols = np.hstack([cols, np.ones((cols.shape[0], 1))])
    q2 = np.asarray(q2, dtype=complex)
    design = np.vstack([cols.real, cols.imag])
    rhs = np.concatenate([q2.real, q2.imag])
    # Scale columns to unit norm: the SDOF columns differ by orders of magnitude across the band.
    scale = np.linalg.norm(design, axis=0)
    sol = np.linalg.lstsq(design / scale, rhs, rcond=None)[0] / scale
    return sol[: len(basis)]


def residual_compliance(modes: ModeTable, freq_hz, q2, f_upto_hz: float) -> float:
    """Quasi-static compliance (m/N) of the modes above a table's band, missing from Eq. (2).

    Well below the band edge the difference between an elastic receptance ``q2`` and the modal
    sum of its table is the flat stiffness line of the truncated modes; this returns the median
    of its real part over ``10 Hz <= f <= f_upto_hz`` (median: robust to the narrow misfits at
    resonances).  Choose ``f_upto_hz`` well below the first mode above the band (half the band
    edge is safe).
    """
    f = np.asarray(freq_hz, dtype=float)
    sel = (f >= 10.0) & (f <= f_upto_hz)
    if not sel.any():
        raise ValueError(f"no frequencies between 10 Hz and f_upto_hz={f_upto_hz} Hz")
    diff = np.asarray(q2, dtype=complex)[sel] - modes.receptance(f[sel])
    return float(np.median(diff.real))


@dataclass(frozen=True, eq=False)
class WheelsetGreensFunctions:
    """The two Green's functions of a half wheelset at the contact point (Eqs. 4 and 6).

    Attributes
    ----------
    half_mass : float
        ``m_w``, half the wheelset mass, kg.
    modes : ModeTable
        ``(f_s, zeta_s, A_s)`` of the contact receptance ``Q^W`` (load at the contact point).
    axle_modes : ModeTable
        ``(f_so, zeta_so, B_s)`` of ``Q^O`` (load at the axle box, response at the contact point).
    speed : float
        Train speed the tables belong to, m/s (0: not rotating).
    contact_residual, axle_residual : float
        Quasi-static compliance (m/N) of modes above the modal band, which Eq. (2) leaves out.
        It is an instantaneous term ``U delta(t)`` of the Green's function, *not* included in
        :meth:`contact` / :meth:`axle` (the paper drops it); a time stepper may add ``U F(t)``
        to the wheel displacement, like a spring in series with the contact.
    """

    half_mass: float
    modes: ModeTable
    axle_modes: ModeTable
    speed: float = 0.0
    contact_residual: float = 0.0
    axle_residual: float = 0.0

    def __post_init__(self):
        """Check and normalise the fields; a bad one raises ``ValueError`` naming it."""
        object.__setattr__(self, "half_mass", positive("half_mass", self.half_mass, "kg"))

    def contact(self, t, order: int = 0) -> np.ndarray:
        """``G^W(t) = t/m_w + sum_s ...`` (Eq. 4 with the corrected sign), m/(N s).

        ``order`` 1 or 2 gives the first or second time integral (m/N, m s/N).
        """
        return greens_function(self.half_mass, self.modes, t, order)

    def axle(self, t, order: int = 0) -> np.ndarray:
        """``G^O(t) = t/m_w + sum_s ...`` (Eq. 6), m/(N s); ``order`` as for :meth:`contact`."""
        return greens_function(self.half_mass, self.axle_modes, t, order)

    def receptance(self, freq_hz, load: str = "contact") -> np.ndarray:
        """Return the receptance these functions represent, m/N, at ``freq_hz`` (Hz, any shape).

        ``-1/(m_w Omega^2) + Q_2 + U``: the rigid part, Eq. (2) with :attr:`modes`
        (``load="contact"``) or :attr:`axle_modes` (``"axle"``), and the residual compliance.
        """
        if choice("load", load, ("contact", "axle")) == "contact":
            table, residual = self.modes, self.contact_residual
        else:
            table, residual = self.axle_modes, self.axle_residual
        return rigid_receptance(self.half_mass, freq_hz) + table.receptance(freq_hz) + residual
