"""The comparison table: each finding of the paper beside ours, with the test that judges it.

Every row carries a :class:`Check`, the criterion its verdict follows from: *reproduced*, *not
reproduced* or *not comparable* (the paper states no number, or the row restates an input, which
agrees by construction and proves nothing).  :func:`summary` counts the verdicts.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field

REPRODUCED = "reproduced"
NOT_REPRODUCED = "not reproduced"
NOT_COMPARABLE = "not comparable"
VERDICTS = (REPRODUCED, NOT_REPRODUCED, NOT_COMPARABLE)

#: the rules a :class:`Check` may apply
RULES = ("relative", "absolute", "same", "at least", "below", "input", "no number")


@dataclass(frozen=True)
class Check:
    """How a row's evidence is judged against the paper.

    Attributes
    ----------
    rule : str
        ``"relative"``: ``|ours - paper| <= max(limit |paper|, floor)``; ``"absolute"``:
        ``|ours - paper| <= limit``; ``"same"``: the facts are equal; ``"at least"``: the evidence
        is ``>= limit`` (a line's prominence, dB); ``"below"``: it is ``< limit``; ``"input"``:
        the row restates an input (``reason`` says which), never counted as agreement;
        ``"no number"``: the paper states nothing to compare with.
    limit : float, optional
        The bound of the rule (a fraction for ``"relative"``, else in the row's unit or dB).
    floor : float
        For ``"relative"``: a least tolerance in the row's unit (a spectrum's resolution: a peak
        is not located better than its bin).
    reason : str
        For ``"input"`` and ``"no number"``: why the row is not comparable.
    """

    rule: str
    limit: float | None = None
    floor: float = 0.0
    reason: str = ""

    def __post_init__(self):
        """Refuse an unknown rule, or a bounded rule without its bound."""
        if self.rule not in RULES:
            raise ValueError(f"rule must be one of {RULES}, got {self.rule!r}")
        if self.rule in ("relative", "absolute", "at least", "below") and self.limit is None:
            raise ValueError(f"rule {self.rule!r} needs a limit")

    def judge(self, paper, evidence) -> str:
        """Judge our ``evidence`` against the paper's value: return the verdict."""
        if self.rule in ("input", "no number") or paper is None or evidence is None:
            return NOT_COMPARABLE
        if self.rule == "same":
            held = str(paper) == str(evidence)
        elif isinstance(evidence, str):  # a number was due and ours is a fact ("vanishes")
            held = False
        elif self.rule == "relative":
            held = abs(evidence - paper) <= max(self.limit * abs(paper), self.floor)
        elif self.rule == "absolute":
            held = abs(evidence - paper) <= self.limit
        elif self.rule == "at least":
            held = evidence >= self.limit
        else:  # below
            held = evidence < self.limit
        return REPRODUCED if held else NOT_REPRODUCED

    def describe(self, unit: str = "", measure: str = "") -> str:
        """Say the criterion in words, e.g. ``"within 2 % (or 2 Hz)"``."""
        of = f"{measure} " if measure else ""
        if self.rule == "relative" and self.limit is not None:
            tol = f"within {100 * self.limit:g} %"
            return tol + (f" (or {self.floor:g} {unit})" if self.floor else "")
        if self.rule == "absolute":
            return f"within {self.limit:g} {unit}".strip()
        if self.rule == "same":
            return "the same fact"
        if self.rule == "at least":
            return f"{of}at least {self.limit:+g} dB"
        if self.rule == "below":
            return f"{of}below {self.limit:+g} dB"
        return f"{'restates an input' if self.rule == 'input' else 'no number'}: {self.reason}"


#: numbers the paper states to three or four digits: reproduced within 2 %
WITHIN_2_PCT = Check("relative", 0.02)
#: a fact stated in words (yes/no)
SAME = Check("same")


def within(fraction: float, floor: float = 0.0) -> Check:
    """Build a ``"relative"`` check: within ``fraction`` of the paper's value, or ``floor``."""
    return Check("relative", fraction, floor)


def restates(reason: str) -> Check:
    """Build an ``"input"`` check: the row restates an input (``reason`` says how)."""
    return Check("input", reason=reason)


@dataclass(frozen=True)
class Row:
    """One finding of the paper and ours.

    Attributes
    ----------
    quantity : str
        What is compared (unique in a report).
    paper, ours : float, str or None
        The paper's value and wheelrail's (a number in ``unit``, a fact or a description, or
        None where one side has no value).
    unit : str
        Unit of both numbers ("" for ratios and facts).
    note : str
        Where the paper states it, or what qualifies ours.
    check : Check
        The criterion the verdict follows from.
    evidence : float or str, optional
        What ``check`` is applied to, when it is not ``ours`` (a line's prominence, dB).
    measure : str
        What ``evidence`` is, for the criterion's text (``"prominence"``).
    group : str
        The part of the paper the row belongs to (the summary counts per group).
    """

    quantity: str
    paper: float | str | None
    ours: float | str | None
    unit: str = ""
    note: str = ""
    check: Check = field(default=WITHIN_2_PCT)
    evidence: float | str | None = None
    measure: str = ""
    group: str = "Sections 3 and 4"

    @property
    def verdict(self) -> str:
        """reproduced, not reproduced or not comparable, by :attr:`check`."""
        return self.check.judge(self.paper, self.ours if self.evidence is None
                                else self.evidence)

    @property
    def criterion(self) -> str:
        """The check in words."""
        return self.check.describe(self.unit, self.measure)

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

    def as_dict(self) -> dict:
        """Return the row for ``comparison.json``: fields, verdict, criterion, difference."""
        return {"quantity": self.quantity, "paper": self.paper, "ours": self.ours,
                "unit": self.unit, "note": self.note, "group": self.group,
                "check": {"rule": self.check.rule, "limit": self.check.limit,
                          "floor": self.check.floor, "reason": self.check.reason},
                "evidence": self.evidence, "measure": self.measure, "verdict": self.verdict,
                "criterion": self.criterion, "difference": self.difference}


def summary(rows: list[Row]) -> dict[str, dict[str, int]]:
    """Count the verdicts per group, and how many not comparable rows restate inputs."""
    out: dict[str, dict[str, int]] = {}
    for group in dict.fromkeys(r.group for r in rows):
        mine = [r for r in rows if r.group == group]
        counts = Counter(r.verdict for r in mine)
        out[group] = {v: counts.get(v, 0) for v in VERDICTS}
        out[group]["restate inputs"] = sum(r.check.rule == "input" for r in mine)
    return out
