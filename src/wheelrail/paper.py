"""The paper's parameters, tables and constants, in one place.

Zhang, Cheng, Sheng & Thompson, *Dynamic wheel-rail interaction at high speed based on
time-domain moving Green's functions*.  Everything here is data quoted from the paper (SI units);
the models take their defaults from it, and nothing else in the package hard-codes a value that
belongs to the paper's case rather than to the physics.  Values that belong to one track (such as
the mid-span load position) are derived from the track they are used with, not taken from here.
"""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

# the conversions the paper's speeds are stated in, re-exported for readers of this module
from .units import kmh_to_ms as kmh_to_ms
from .units import ms_to_kmh as ms_to_kmh

# ---- Table 1: the slab track (half track, one rail) -------------------------------------------
#: Table 1, laid out as a track is written to TOML: rail, pad and the fastener spacing ``L``.
TABLE_1 = MappingProxyType({
    "rail": MappingProxyType({
        "density": 7850.0,  # rho, kg/m^3
        "young": 2.1e11,  # E, Pa
        "shear": 0.81e11,  # G, Pa
        "area": 7.69e-3,  # A, m^2
        "inertia": 30.55e-6,  # I, m^4
        "shear_coefficient": 0.4,  # kappa
        "loss_factor": 0.0,  # eta_r: the paper's rail is undamped
    }),
    "pad": MappingProxyType({
        "stiffness": 5.5e7,  # k_p, N/m
        "damping": 7535.0,  # c_p, N s/m
        "length": 0.25,  # b_s, m (the paper's "width of the rail pad", along the rail)
    }),
    "sleeper_spacing": 0.65,  # L, m
})

# ---- the wheelset (Section 3.1) ---------------------------------------------------------------
#: total wheelset mass the paper states, kg (the FE model of the default geometry has 1104.8 kg)
WHEELSET_MASS = 1105.2
#: rolling radius R, m
WHEELSET_RADIUS = 0.43
#: material loss factor eta of the wheelset (the damping ratios at rest are eta/2 = 0.001)
WHEELSET_LOSS_FACTOR = 0.002
#: circumferential orders -10..10 are included
WHEELSET_ORDERS = 10
#: half the axle load, the static contact force P_0 per wheel, N
HALF_AXLE_LOAD = 80e3


@dataclass(frozen=True)
class Table2Row:
    """One row of Table 2: a non-rotating mode and the resonances it splits into in rotation.

    Attributes
    ----------
    m : int
        Circumferential order (number of nodal diameters) of the mode at rest.
    f0_hz, zeta0 : float
        Natural frequency (Hz) and damping ratio at rest.
    f200_hz, zeta200, f400_hz, zeta400 : tuple of (float, float)
        The lower and upper fixed-frame resonance (Hz) and their damping ratios at 200 and
        400 km/h (the two entries are equal for ``m = 0``, which does not split).
    """

    m: int
    f0_hz: float
    zeta0: float
    f200_hz: tuple[float, float]
    zeta200: tuple[float, float]
    f400_hz: tuple[float, float]
    zeta400: tuple[float, float]


def _row(m, f0, z0, f200, z200, f400, z400) -> Table2Row:
    # the paper quotes damping ratios in per cent
    pct = tuple(0.01 * z for z in z200), tuple(0.01 * z for z in z400)
    return Table2Row(m, f0, 0.01 * z0, f200, pct[0], f400, pct[1])


#: Table 2: modal damping ratios of the wheelset at rest, at 200 and at 400 km/h.
TABLE_2 = (
    _row(1, 119.0, 0.100, (105.5, 132.5), (0.110, 0.090), (92.0, 146.0), (0.119, 0.081)),
    _row(1, 351.5, 0.100, (345.0, 359.5), (0.102, 0.098), (340.0, 369.0), (0.102, 0.095)),
    _row(1, 899.5, 0.101, (897.5, 902.0), (0.100, 0.100), (895.5, 905.0), (0.100, 0.099)),
    _row(1, 1504.0, 0.100, (1498.0, 1509.0), (0.100, 0.100), (1492.0, 1515.0), (0.101, 0.099)),
    _row(2, 2154.0, 0.102, (2130.0, 2177.0), (0.102, 0.098), (2107.0, 2201.0), (0.103, 0.096)),
    _row(2, 2515.0, 0.094, (2474.0, 2555.0), (0.102, 0.099), (2434.0, 2596.0), (0.105, 0.096)),
    _row(3, 2825.0, 0.107, (2776.0, 2874.0), (0.099, 0.095), (2727.0, 2922.0), (0.103, 0.097)),
    _row(0, 3291.0, 0.100, (3292.0, 3292.0), (0.098, 0.098), (3292.0, 3292.0), (0.101, 0.101)),
    _row(4, 3547.0, 0.099, (3473.0, 3619.0), (0.102, 0.098), (3401.0, 3692.0), (0.104, 0.096)),
    _row(1, 3797.0, 0.101, (3774.0, 3821.0), (0.101, 0.100), (3752.0, 3844.0), (0.102, 0.099)),
)

# ---- speeds and grids -------------------------------------------------------------------------
#: the train speeds of the paper, km/h
SPEEDS_KMH = (200.0, 400.0)
#: the same in m/s
SPEEDS = tuple(kmh_to_ms(v) for v in SPEEDS_KMH)
#: the speed of every interaction case of Section 4, m/s
SPEED = kmh_to_ms(400.0)

#: highest load frequency of the rail's Green's function, Hz (Section 3.3)
RAIL_F_MAX_HZ = 4000.0
#: load-frequency resolution of the rail's Green's function, Hz
RAIL_DF_HZ = 0.5
#: harmonics j = -15..15 of the moving-load series
RAIL_HARMONICS = 15
#: time step of the interaction solution, s (16 kHz sampling)
TIME_STEP = 6.25e-5

#: the wheelset receptance grid: 0.5 Hz steps up to this frequency, 1 Hz steps above, Hz
GRID_SPLIT_HZ = 2000.0
#: lowest frequency of the wheelset receptance grid used for the identification, Hz
GRID_F_MIN_HZ = 10.0
#: highest frequency of the wheelset receptance grid, Hz
GRID_F_MAX_HZ = 4000.0


def frequency_grid(f_min_hz: float = GRID_F_MIN_HZ, f_max_hz: float = GRID_F_MAX_HZ) -> np.ndarray:
    """Return the paper's wheelset receptance grid (Section 3.1), Hz.

    0.5 Hz steps from ``f_min_hz`` to 2 kHz and 1 Hz steps from 2 kHz to ``f_max_hz``
    (inclusive); the finer steps give better damping estimates of the low modes.
    """
    fine = np.arange(f_min_hz, min(f_max_hz, GRID_SPLIT_HZ), 0.5)
    coarse = np.arange(max(f_min_hz, GRID_SPLIT_HZ), f_max_hz + 1e-9, 1.0)
    return np.concatenate([fine, coarse])


# ---- contact (Eqs. 9, 10) ---------------------------------------------------------------------
#: coefficient of the Hertz contact compliance of Eq. (10), m/N^(2/3) at R = 1 m
HERTZ_COMPLIANCE_COEFFICIENT = 3.86e-8
#: exponent of the rolling radius in Eq. (10)
HERTZ_RADIUS_EXPONENT = -0.115


# ---- the cases of Section 4 -------------------------------------------------------------------
#: every case runs over this many sleeper bays
BAYS = 150
#: depth e (m) and length l (m) of the rail indentation of Eq. (14)
INDENTATION_DEPTH = 0.35e-3
INDENTATION_LENGTH = 0.06
#: the indentation lies at mid-span between these sleepers
INDENTATION_SLEEPERS = (75, 76)
#: order and amplitude (m) of the wheel polygonisation of Section 4.2.1
POLYGON_ORDER = 20
POLYGON_AMPLITUDE = 0.06e-3
#: amplitude (m) and wavelengths (m) of the rail corrugation of Section 4.2.2
CORRUGATION_AMPLITUDE = 0.01e-3
CORRUGATION_WAVELENGTHS = (50.5e-3, 51.6e-3)
#: distance between the two wheelsets of a bogie, m (Section 4.3.2: at 0 and -2.5 m)
BOGIE_WHEELBASE = 2.5


# ---- the paper's stated results (what the report compares ours with) --------------------------
# These are outputs of the paper's models, not inputs: nothing in the package computes with them.

#: P2 frequency, where the wheel and rail receptances cross, Hz (Section 3.2, Fig. 4; again the
#: P2 peak of the impact spectra, Sections 4.3, 4.4)
P2_HZ = 68.0
#: rail-on-pad resonance of the stationary mid-span receptance, Hz (Section 3.2, Fig. 4)
RAIL_ON_PAD_HZ = 190.0
#: pinned-pinned peak of the stationary receptance, Hz (Section 3.2, Fig. 4)
PINNED_PINNED_HZ = 940.0
#: the pinned-pinned peak split by the 400 km/h load, lower and upper, Hz (Section 3.3, Figs. 6b,
#: 7b)
PINNED_PINNED_SPLIT_HZ = (858.0, 1028.0)
#: the second pinned-pinned peak split at 400 km/h, lower and upper, Hz (Section 3.3, Fig. 7b)
SECOND_PINNED_PINNED_SPLIT_HZ = (2414.0, 2752.0)
#: rail-on-pad peak of the moving Green's function's spectrum at 400 km/h, Hz (Section 3.3,
#: Figs. 6b, 7b)
RAIL_ON_PAD_MOVING_HZ = 180.0
#: receptance of the linearised contact spring, m/N (Section 3.2)
CONTACT_SPRING_RECEPTANCE = 6.58e-10
#: sleeper-passing frequency c/L at 400 km/h, Hz (Section 3.2)
SLEEPER_PASSING_HZ = 171.0
#: sleeper-passing time L/c at 400 km/h, s (Section 3.1)
SLEEPER_PASSING_TIME = 5.85e-3
#: wheel rotation frequency at 400 km/h, Hz (Section 3.2)
ROTATION_HZ = 41.0

#: the spectral line of the parametric force that rotation changes most, 2c/L, Hz (Section 4.1,
#: Fig. 10b)
PARAMETRIC_ROTATION_LINE_HZ = 342.0
#: the rotating resonance the paper puts beside that line, Hz (Section 4.1, Table 2)
PARAMETRIC_ROTATING_RESONANCE_HZ = 340.0
#: where in the bay the parametric force is largest and smallest, in bays from a sleeper
#: (Section 4.1: "maximum above the sleepers and minimum at mid-span")
PARAMETRIC_MAX_BAY = 0.0
PARAMETRIC_MIN_BAY = 0.5

#: the order-20 polygon's wavelength 2 pi R/20, m, and rms amplitude, dB re 1 um (Section 4.2.1)
POLYGON_WAVELENGTH = 0.135
POLYGON_RMS_DB = 32.6
#: the polygon's excitation frequency at 400 km/h, Hz (Section 4.2.1, Fig. 11b)
POLYGON_HZ = 823.0
#: its sidebands f_P + n c/L, keyed by n, Hz (Section 4.2.1, Fig. 11b)
POLYGON_SIDEBANDS_HZ = MappingProxyType({-1: 651.0, 1: 994.0, 2: 1166.0})
#: its contact harmonics k f_P, keyed by k, Hz (Section 4.2.1; 2496 is the paper's misprint of
#: 3 x 823 = 2469)
POLYGON_HARMONICS_HZ = MappingProxyType({2: 1646.0, 3: 2496.0})
#: the polygon's steady period, 27 bays = 130 wavelengths, m (Section 4.2.1)
POLYGON_PERIOD = 17.55

#: the corrugations' excitation frequencies c/lambda at 400 km/h, Hz, in the order of
#: :data:`CORRUGATION_WAVELENGTHS` (Section 4.2.2)
CORRUGATION_HZ = (2201.0, 2154.0)
#: the 50.5 mm corrugation's steady period, 101 bays = 1300 wavelengths, m (Section 4.2.2)
CORRUGATION_PERIOD = 65.65

#: the sleeper-passing multiples "clearly seen" in the impact spectrum, Hz (Section 4.3,
#: Fig. 16b)
IMPACT_LINES_HZ = (171.0, 342.0, 513.0, 684.0, 854.0, 1196.0, 1368.0, 1537.0, 1710.0, 1880.0)
#: the same for the two wheelsets' spectra, Hz (Section 4.4, Fig. 19)
BOGIE_IMPACT_LINES_HZ = (171.0, 342.0, 513.0, 684.0, 854.0, 1196.0, 1368.0, 1537.0, 1710.0)
#: the characteristic frequencies (dips of the smallest singular value of Eq. 12), Hz: one
#: wheelset (Section 4.3, Fig. 17) and two wheelsets 2.5 m apart (Section 4.4, Fig. 20)
CHARACTERISTIC_ONE_HZ = (68.0, 93.0, 147.0, 337.0, 367.0, 907.0)
CHARACTERISTIC_TWO_HZ = (91.0, 141.0, 230.0, 349.0, 377.0, 907.0)
#: how the paper reads Fig. 20 against Fig. 17 (Section 4.4): each one-wheelset dip and the
#: two-wheelset dip it becomes, Hz; None: "the dip at 68 Hz now becomes a broad peak"
CHARACTERISTIC_MOVES_HZ = MappingProxyType({68.0: None, 93.0: 91.0, 147.0: 141.0, 337.0: 349.0,
                                            367.0: 377.0, 907.0: 907.0})
#: "a new dip at 230 Hz" of two wheelsets, Hz (Section 4.4)
CHARACTERISTIC_NEW_HZ = 230.0
#: the characteristic frequencies at which the impact force shows no peak, Hz (Section 4.3:
#: "except for 337 Hz")
CHARACTERISTIC_NOT_IN_FORCE_HZ = (337.0,)
