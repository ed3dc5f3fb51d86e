"""The paper's claims as records (``claims.yaml``), and their evaluation against a run's measurements.

A record names the claim, the paper's value, the criterion of agreement, the function of
:mod:`wheelmaint.reproduce.findings` that computes wheelmaint's value, the note that explains the
verdict and the cause when it differs. A claim whose value depends on the wear law is evaluated
once per law, every other claim once.

>>> records = load_claims()                          # doctest: +SKIP
>>> evaluations = evaluate(records, measurements)    # doctest: +SKIP
>>> claims_table(evaluations, ("paper", "energy"))   # doctest: +SKIP
"""

from __future__ import annotations

import math
import operator
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from string import Template
from typing import TYPE_CHECKING

import pandas as pd
import yaml

from .plan import THRESHOLDS

if TYPE_CHECKING:
    from .measure import Measurements


__all__ = [
    "AGREES",
    "DIFFERS",
    "CAUSES",
    "CLAIMS_FILE",
    "Criterion",
    "ClaimRecord",
    "Finding",
    "Evaluation",
    "load_claims",
    "evaluate",
    "claims_table",
    "verdict_under",
]

AGREES = "agrees"
DIFFERS = "differs"
#: Why a claim can differ, as the report groups them.
CAUSES = {
    "paper": "The paper's own numbers contradict each other",
    "frequency": "Consequences of the paper's speeds being computed for another fixed frequency (Section 5 "
    "arithmetic): at the model's f2 they are not integer speeds",
    "model": "The model's physics says otherwise",
}
CLAIMS_FILE = Path(__file__).with_name("claims.yaml")
NOT_APPLICABLE = "n/a"

#: Criteria that compare the tested quantity x with a limit: (operator, how the report writes it).
_COMPARISONS: dict[str, tuple[Callable[[float, float], bool], str]] = {
    "at_most": (operator.le, "<="),
    "at_least": (operator.ge, ">="),
    "below": (operator.lt, "<"),
    "above": (operator.gt, ">"),
}


@dataclass(frozen=True)
class Criterion:
    """When a claim agrees: x compared with a limit, x within a tolerance of a target, or a condition that holds.

    ``kind`` is one of at_most, at_least, below, above (x against ``limit``), within (|x - target| <=
    ``limit``) or holds (x is a truth value, ``condition`` says what it tests). ``quantity`` names x.
    """

    kind: str
    limit: float = math.nan
    target: float = math.nan
    quantity: str = "x"
    condition: str = ""

    @classmethod
    def from_record(cls, spec: Mapping) -> Criterion:
        """From a record's ``criterion`` mapping; limits may name a threshold of :data:`~.plan.THRESHOLDS`."""
        spec = dict(spec)
        quantity = spec.pop("quantity", "x")
        if "holds" in spec:
            return cls("holds", quantity=quantity, condition=str(spec["holds"]))
        if "within" in spec:
            return cls("within", _threshold(spec["within"]), float(spec["of"]), quantity)
        (kind, limit), *rest = spec.items()
        if kind not in _COMPARISONS or rest:
            raise ValueError(f"criterion must be one of holds, within/of, {', '.join(_COMPARISONS)}; got {spec}")
        return cls(kind, _threshold(limit), quantity=quantity)

    def agrees(self, x: float | bool) -> bool:
        if self.kind == "holds":
            return bool(x)
        if self.kind == "within":
            return abs(float(x) - self.target) <= self.limit
        return bool(_COMPARISONS[self.kind][0](float(x), self.limit))

    def text(self, args: Mapping) -> str:
        """The criterion in words, for the report (``args``: the record's arguments, for placeholders)."""
        if self.kind == "holds":
            return Template(self.condition).substitute(_placeholders(args))
        if self.kind == "within":
            return f"|{self.quantity} - {self.target:g}| <= {self.limit:g}"
        return f"{self.quantity} {_COMPARISONS[self.kind][1]} {self.limit:g}"


def _placeholders(args: Mapping, **facts: str) -> dict[str, str]:
    """What a note or a condition may name: the thresholds, the record's args (numbers as %g), the facts."""
    named = {**THRESHOLDS, **args}
    return {**{k: f"{v:g}" if isinstance(v, float | int) else str(v) for k, v in named.items()}, **facts}


def _threshold(value) -> float:
    if isinstance(value, str):
        if value not in THRESHOLDS:
            raise ValueError(f"unknown threshold {value!r}; known: {', '.join(THRESHOLDS)}")
        return float(THRESHOLDS[value])
    return float(value)


@dataclass(frozen=True)
class ClaimRecord:
    """One claim of the paper, as claims.yaml states it."""

    id: str
    figure: str
    section: str  # the report section that tests it (a ${claims_<section>} placeholder of the template)
    claim: str
    paper: str  # the paper's value, in words
    compute: str  # name of the function of wheelmaint.reproduce.findings that computes wheelmaint's value
    criterion: Criterion
    cause: str = "model"  # where it differs: "model", "paper" (contradicts itself) or "frequency" (see CAUSES)
    wear_law: bool = False  # its value depends on the wear law: evaluated once per law
    args: Mapping = field(default_factory=dict)  # keyword arguments of the function
    notes: Mapping[str, str] = field(default_factory=dict)  # note templates by key; the function picks one
    #: a calibration target (or fixed by one): it agrees because the parameters were fitted to it, and tests nothing
    by_construction: bool = False

    @classmethod
    def from_mapping(cls, entry: Mapping) -> ClaimRecord:
        entry = dict(entry)
        note = entry.pop("note", "")
        record = cls(
            criterion=Criterion.from_record(entry.pop("criterion")),
            notes=dict(note) if isinstance(note, Mapping) else {"default": str(note)},
            args=dict(entry.pop("args", {}) or {}),
            **entry,
        )
        if record.cause not in CAUSES:
            raise ValueError(f"{record.id}: cause must be one of {sorted(CAUSES)}, got {record.cause!r}")
        return record

    def note(self, finding: Finding, law: str | None) -> str:
        """The note the finding picked; placeholders: the finding's facts, the record's args, the thresholds, law."""
        template = self.notes.get(finding.note, "" if finding.note == "default" else None)
        if template is None:
            raise KeyError(f"{self.id}: no note {finding.note!r} in claims.yaml")
        return Template(template).substitute(_placeholders(self.args, law=law or "", **finding.facts))


def load_claims(path: str | Path = CLAIMS_FILE) -> list[ClaimRecord]:
    """The claim records of claims.yaml, in the order of the report; ids are unique."""
    entries = yaml.safe_load(Path(path).read_text(encoding="utf-8"))
    records = [ClaimRecord.from_mapping(e) for e in entries]
    ids = [r.id for r in records]
    duplicates = sorted({i for i in ids if ids.count(i) > 1})
    if duplicates:
        raise ValueError(f"duplicate claim ids in {path}: {', '.join(duplicates)}")
    return records


@dataclass(frozen=True)
class Finding:
    """What a findings function computed for a claim.

    ``test`` is the quantity the criterion tests (a truth value for "holds"); ``number`` the
    headline number of claims.csv (default: ``test``); ``text`` wheelmaint's value in words;
    ``facts`` fill the placeholders of the note ``note`` names.
    """

    test: float | bool
    text: str
    number: float | None = None
    facts: Mapping[str, str] = field(default_factory=dict)
    note: str = "default"


@dataclass(frozen=True)
class Evaluation:
    """A claim evaluated once (``law`` None: it does not depend on the wear law) or under one wear law."""

    record: ClaimRecord
    law: str | None
    finding: Finding

    @property
    def verdict(self) -> str:
        return AGREES if self.record.criterion.agrees(self.finding.test) else DIFFERS

    @property
    def number(self) -> float:
        value = self.finding.number if self.finding.number is not None else self.finding.test
        return float(value)

    @property
    def note(self) -> str:
        return self.record.note(self.finding, self.law)


def evaluate(
    records: list[ClaimRecord], measurements: Measurements, compute: Mapping[str, Callable]
) -> list[Evaluation]:
    """Every record under every wear law it depends on; ``compute`` maps function names to findings functions."""
    evaluations = []
    for record in records:
        func = compute[record.compute]
        for law in measurements.laws if record.wear_law else (None,):
            evaluations.append(Evaluation(record, law, func(measurements, law, **record.args)))
    return evaluations


def claims_table(evaluations: list[Evaluation], laws: tuple[str, ...]) -> pd.DataFrame:
    """claims.csv: one row per claim, the headline value and verdict, then value, verdict, note and cause per law.

    The headline columns hold a law-independent claim's one value, and the headline law's (``laws[0]``) value of a
    claim that depends on the wear law; the per-law columns of a law-independent claim read "n/a".
    """
    by_id: dict[str, dict[str | None, Evaluation]] = {}
    for e in evaluations:
        by_id.setdefault(e.record.id, {})[e.law] = e
    rows = []
    for key, evaluated in by_id.items():
        main = evaluated.get(None) or evaluated[laws[0]]
        record = main.record
        row = {
            "id": key,
            "figure": record.figure,
            "section": record.section,
            "claim": record.claim,
            "paper": record.paper,
            "criterion": record.criterion.text(record.args),
            "depends_on_wear_law": "yes" if record.wear_law else "no",
            "by_construction": "yes" if record.by_construction else "no",
        }
        row.update(_columns(main, ""))
        for law in laws:
            row.update(_columns(evaluated.get(law), f"_{law}"))
        rows.append(row)
    return pd.DataFrame(rows)


def _columns(e: Evaluation | None, suffix: str) -> dict:
    if e is None:
        values = (NOT_APPLICABLE, math.nan, NOT_APPLICABLE, "", "")
    else:
        values = (e.finding.text, e.number, e.verdict, e.note, e.record.cause if e.verdict == DIFFERS else "")
    names = ("wheelmaint", "wheelmaint_number", "verdict", "note", "cause_if_differs")
    return {f"{name}{suffix}": value for name, value in zip(names, values, strict=True)}


def verdict_under(table: pd.DataFrame, law: str) -> pd.Series:
    """Each claim's verdict under wear law ``law`` (the one verdict of a law-independent claim)."""
    return table[f"verdict_{law}"].where(table["depends_on_wear_law"] == "yes", table["verdict"])
