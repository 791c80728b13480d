"""The comparison table: one row per number the paper states, beside ours."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Row:
    """One number of the paper and ours.

    Attributes
    ----------
    quantity : str
        What is compared.
    paper, ours : float, str or None
        The paper's value and wheelrail's (a number in ``unit``, a yes/no fact, or None where
        one side has no value).
    unit : str
        Unit of both numbers ("" for ratios and facts).
    note : str
        Where the paper states it, or what qualifies ours.
    """

    quantity: str
    paper: float | str | None
    ours: float | str | None
    unit: str = ""
    note: str = ""

    @property
    def difference(self) -> str:
        """``(ours - paper)/paper`` in per cent for numbers, agreement for facts, else "-"."""
        if self.paper is None or self.ours is None:
            return "-"
        if isinstance(self.paper, str) or isinstance(self.ours, str):
            return "agrees" if str(self.paper) == str(self.ours) else "differs"
        if self.paper == 0:
            return f"{self.ours - self.paper:+.3g} {self.unit}".strip()
        return f"{100.0 * (self.ours - self.paper) / abs(self.paper):+.1f} %"


def rows_from_pairs(table2, pairs: dict) -> list[Row]:
    """Build the Table 2 rows: each of the paper's modes beside its nearest one of ours.

    Ours is the mode of the same order nearest in frequency at rest, with its split resonances
    and damping ratios.

    ``table2`` is :data:`wheelrail.paper.TABLE_2`; ``pairs`` maps km/h (200, 400) to
    ``FlexibleWheelset.resonance_pairs`` (lists of ``ResonancePair``) at that speed.
    """
    rows = []
    for entry in table2:
        ours = {kmh: min((p for p in found if p.m == entry.m),
                         key=lambda p: abs(p.f0_hz - entry.f0_hz))
                for kmh, found in pairs.items()}
        label = f"Table 2, m = {entry.m}, {entry.f0_hz:g} Hz"
        rows.append(Row(f"{label}: natural frequency at rest", entry.f0_hz,
                        ours[400.0].f0_hz, "Hz", "Table 2"))
        for kmh, f_pair, z_pair in ((200.0, entry.f200_hz, entry.zeta200),
                                    (400.0, entry.f400_hz, entry.zeta400)):
            p = ours[kmh]
            lower, upper = (p.f_lower_hz, p.zeta_lower), (p.f_upper_hz, p.zeta_upper)
            sides = (("lower ", lower), ("upper ", upper)) if entry.m else (("", lower),)
            for i, (side, (f_ours, zeta_ours)) in enumerate(sides):
                name = f"{label}: {side}resonance at {kmh:.0f} km/h"
                rows.append(Row(name, f_pair[i], f_ours, "Hz", "Table 2"))
                rows.append(Row(name.replace("resonance", "damping ratio"), 100 * z_pair[i],
                                100 * zeta_ours, "%", "Table 2"))
    return rows
