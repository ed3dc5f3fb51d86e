"""The model's behavioural fingerprint: when an atlas is valid for this code.

An atlas (:mod:`wheelmaint.atlas.store`) holds growth measured by the physics code of the day. It
stays valid for later code exactly as long as that code still *computes the same thing*, whatever
its text. The fingerprint says so by behaviour: a small probe set, measured by the code that made
the atlas and stored in the atlas's provenance (``meta["fingerprint"]``), which later code must
reproduce within stated tolerances (:data:`TOLERANCES`):

- ``linear``: the eigenvalue f2 [Hz], the lateral growth rate [1/s] and every mode's eigenvalue
  (modulus and real part [1/s]) of the linearised model at the reference diameter, at the probe
  speeds and one grid speed outside the Hopf band (the Jacobian: masses, stiffnesses, damping,
  creep and friction slopes, eqs. 1-14);
- ``band``: the Hopf band's edges [km/h] and its peak growth rate [1/s] (the Routh-Hurwitz margin);
- ``growth``: short growth points on the atlas's own grid, with its settings: families n, 2n, 3n
  (both classes), both wear laws, both sides of the integer (detunings near -0.03 and +0.03), at
  two speeds inside the band; each gives n, e-folds per mm, the phase
  drift and the seed-free accumulation (the DOP853 kernel, the wear laws and their booking, the
  profile filter, spin-up and wear feedback, eqs. 15-20);
- ``cycle``: a short RK4 run from the kick on the vehicle's initial polygon, its lateral amplitude
  [m] and smallest normal force [N] (the RK4 kernel and the time-domain path).

An atlas built by the linear-response solver (``atlas build --method fast``) is probed the way it
was built: its growth probes are ``fast_growth`` points (:func:`~wheelmaint.wear.fastgrowth.fast_growth`
at the same grid points, the limit cycle's shooting and the Floquet response), and two ``growth``
probes (wear runs) sit at points of its fallback band, which it measured by wear runs (family 2's
coincident orders at the grid detunings nearest -0.0075 and +0.0075).

Recording (:func:`record_fingerprint`, ``wheelmaint atlas fingerprint FILE``) first requires the
probe to reproduce the atlas's own stored values where they coincide (every growth point and f2 is
an atlas point), so the stored probe describes the code that made the growth table. At load
(:func:`fingerprint_problem`) the verdict is cached in the user's cache dir, keyed by the syntax
tree hash of the physics sources (:func:`model_version`), the parameter set
and the fingerprint: a refactor that keeps behaviour costs one probe run, then nothing.
"""

from __future__ import annotations

import ast
import functools
import hashlib
import json
import math
import tomllib
from collections.abc import Sequence
from dataclasses import astuple, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..analysis.stability import hopf_band, stability_at
from ..errors import InputError
from ..model.state import YW
from ..parameter_specs import specs_from_table
from ..parameters import VehicleParameters
from ..units import kmh_to_ms
from .growth import GrowthSettings, cache_dir, measure_growth

if TYPE_CHECKING:
    import pandas as pd


__all__ = [
    "FINGERPRINT_FORMAT",
    "TOLERANCES",
    "allowance",
    "plan_probes",
    "measure_probes",
    "compare_probes",
    "compare_with_table",
    "fingerprint_problem",
    "fingerprint_summary",
    "model_version",
]

#: Version of the fingerprint's layout in the atlas meta.
FINGERPRINT_FORMAT = 1

#: Tolerance of each probed quantity: (rtol, atol); a value passes when
#: ``|new - recorded| <= atol + rtol |recorded|``. A parameter changed by 1e-12, a stand-in for a
#: refactor that reorders floating-point arithmetic, moves them by less than 0.04 of these
#: tolerances (growth: 2e-6 of them; ``bench/fingerprint.py``), while the growth tolerance is four
#: orders below the method's own error (about 1 %, ``docs/decisions.md``): code that passes gives an
#: atlas no rebuild could tell apart in any decision.
TOLERANCES: dict[str, tuple[float, float]] = {
    "f2_hz": (1e-9, 0.0),
    "growth_rate_per_s": (1e-9, 1e-9),
    "mode_abs_per_s": (1e-8, 1e-8),
    "mode_re_per_s": (1e-8, 1e-8),
    "lower_kmh": (0.0, 1e-6),
    "upper_kmh": (0.0, 1e-6),
    "peak_growth_rate_per_s": (1e-8, 1e-9),
    "order_ratio": (1e-9, 0.0),
    "efolds_per_mm": (1e-6, 1e-6),
    "phase_rad_per_mm": (1e-6, 1e-6),
    "seed_free_um_per_mm": (1e-6, 1e-6),
    "amplitude_m": (1e-8, 1e-15),
    "min_fz_n": (1e-9, 0.0),
}

#: The growth probes' detunings: the grid detuning nearest each of these (both sides of the integer).
#: A measuring run lasts max(300, ceil(6 / |k n - m|)) revolutions (GrowthSettings.revolutions_for);
#: where 6 / |k n - m| is an integer (every grid detuning from -0.02 to 0.02) a change of n by
#: rounding can add a revolution and move the growth by ~1e-2. At |k n - m| >= 0.03 the run is the
#: minimum 300 revolutions whatever the rounding, so the probe is as stable as the physics.
_SIDE_DETUNINGS = (-0.03, 0.03)
#: A fast atlas's wear-run probes: family 2's coincident points at the grid detunings nearest these,
#: inside the fast solver's fallback band and its shortest runs there (800 revolutions).
_FALLBACK_DETUNINGS = (-0.0075, 0.0075)
#: Length of the time-domain probe [s] and the window its amplitude is taken over [s].
_CYCLE_DURATION_S = 0.3
_CYCLE_WINDOW_S = 0.05


# --- the model version: the syntax tree of the physics code --------------------------------------

#: The code whose behaviour the growth figures depend on. Its syntax tree, without docstrings,
#: comments and formatting, is hashed into the model version: the key under which this code's
#: verdict on an atlas's fingerprint is cached (the atlas stays valid while the code reproduces
#: the fingerprint, :mod:`wheelmaint.wear.fingerprint`). (The grid of an atlas, orders and
#: detunings included, is stored in the file itself.)
_PHYSICS_SOURCES = (
    "parameters.py",
    "parameter_specs.py",  # the unit scale of every vehicle-file value
    "parameter_specs.toml",  # the table it reads (its data, not its comments or layout)
    "laws",
    "model",
    "analysis/stability.py",
    "analysis/timedomain.py",
    "wear/evolution.py",
    "wear/growth.py",
    "wear/fastgrowth.py",  # a fast atlas's figures (issue 26, round 7)
    "wear/fastgrowth_kernel.py",
)
_PACKAGE = Path(__file__).resolve().parents[1]


def _strip_docstrings(tree: ast.AST) -> ast.AST:
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if isinstance(body, list) and body and isinstance(body[0], ast.Expr):
            value = body[0].value
            if isinstance(value, ast.Constant) and isinstance(value.value, str):
                node.body = body[1:] or [ast.Pass()]  # type: ignore[attr-defined]
    return tree


@functools.lru_cache(maxsize=1)
def model_version() -> str:
    """A 16-hex-digit digest of the physics code and tables (:data:`_PHYSICS_SOURCES`), blind to
    docstrings, comments and formatting, so it changes whenever the physics can, and only then.

    It does not by itself invalidate an atlas: it keys the cached verdict of whether this code
    reproduces an atlas's behavioural fingerprint (:func:`~wheelmaint.wear.fingerprint.fingerprint_problem`).
    """
    digest = hashlib.sha256()
    files: list[Path] = []
    for entry in _PHYSICS_SOURCES:
        target = _PACKAGE / entry
        files.extend(sorted(target.rglob("*.py")) if target.is_dir() else [target])
    for path in files:
        text = path.read_text(encoding="utf-8")
        if path.suffix == ".toml":  # the parameter table: the specs it makes, in its order (0 and 0.0 alike)
            code = json.dumps([astuple(spec) for spec in specs_from_table(tomllib.loads(text), path.name)])
        else:
            code = ast.dump(_strip_docstrings(ast.parse(text)), annotate_fields=False)
        digest.update(str(path.relative_to(_PACKAGE)).encode())
        digest.update(code.encode())
    return digest.hexdigest()[:16]


# --- which probes -------------------------------------------------------------------------------


def _nearest(values: Sequence[float], target: float) -> float | None:
    side = [float(v) for v in values if v * target > 0]
    return min(side, key=lambda v: abs(v - target)) if side else None


def plan_probes(
    vehicle: VehicleParameters, grid: dict[str, Any], points: Sequence[Any], method: str = "time-domain"
) -> list[dict[str, Any]]:
    """The probe set for an atlas grid (``meta["grid"]``), without values.

    Parameters
    ----------
    vehicle : VehicleParameters
        The atlas's parameter set.
    grid : dict
        The atlas grid: ``speeds_kmh``, ``wear_laws``, ``families``, ``detunings``,
        ``reference_diameter_mm``.
    points : sequence of AtlasPoint
        The grid's points (:func:`~wheelmaint.atlas.store.atlas_points`); the growth probes are
        chosen among them, so the atlas's own table holds their values.
    method : str
        How the atlas was built (``build_method``): "time-domain", or "fast" (growth probes by the
        linear-response solver, plus two wear-run probes inside its fallback band).

    Returns
    -------
    list of dict
        One JSON-ready dict per probe (``probe`` names the kind; see the module docstring).
    """
    reference_m = float(grid["reference_diameter_mm"]) / 1e3
    speeds = [float(s) for s in grid["speeds_kmh"]]
    in_band = [s for s in speeds if stability_at(vehicle.replace(diameter=reference_m), kmh_to_ms(s)).growth_rate > 0]
    outside = [s for s in speeds if s not in in_band]
    probe_speeds = sorted({in_band[len(in_band) // 4], in_band[(3 * len(in_band)) // 4]}) if in_band else []
    probes: list[dict[str, Any]] = [
        {"probe": "linear", "speed_kmh": s, "diameter_m": reference_m} for s in probe_speeds + outside[-1:]
    ]
    probes.append({"probe": "band"})
    if not probe_speeds:
        return probes
    a, b = probe_speeds[0], probe_speeds[-1]
    laws, families, detunings = list(grid["wear_laws"]), list(grid["families"]), list(grid["detunings"])
    kind = "fast_growth" if method == "fast" else "growth"
    wanted: list[tuple[str, int, bool, float | None, float, str]] = []
    classes = [(k, c) for k in families for c in ((True,) if k == 1 else (True, False))]
    for i, law in enumerate(laws):
        for j, (k, coincident) in enumerate(classes):
            first, second = (a, b) if (i + j) % 2 == 0 else (b, a)
            wanted.append((law, k, coincident, _nearest(detunings, _SIDE_DETUNINGS[0]), first, kind))
            wanted.append((law, k, coincident, _nearest(detunings, _SIDE_DETUNINGS[1]), second, kind))
    if method == "fast" and 2 in families:
        from .fastgrowth import FastGrowthSettings  # loaded for a fast atlas's probe only

        # the grid detunings a fast build measures by wear runs for family 2's coincident (even) orders
        inside = [d for d in detunings if FastGrowthSettings().falls_back(2, 2, d)]
        for law, detuning, speed in zip((laws[0], laws[-1]), _FALLBACK_DETUNINGS, (a, b), strict=True):
            wanted.append((law, 2, True, _nearest(inside, detuning), speed, "growth"))
    by_key = {(p.wear_law, p.family, bool(p.coincident), p.nominal_detuning, p.speed_kmh): p for p in points}
    for law, k, coincident, nominal, speed, probe_kind in dict.fromkeys(wanted):  # in order, once each
        point = by_key.get((law, k, coincident, nominal, speed))
        if point is not None:
            probes.append(
                {
                    "probe": probe_kind,
                    "speed_kmh": point.speed_kmh,
                    "wear_law": point.wear_law,
                    "family": point.family,
                    "coincident": bool(point.coincident),
                    "nominal_detuning": point.nominal_detuning,
                    "order": point.order,
                    "diameter_m": point.diameter_m,
                }
            )
    probes.append({"probe": "cycle", "speed_kmh": a, "duration_s": _CYCLE_DURATION_S})
    return probes


# --- measuring them -----------------------------------------------------------------------------


def _measure_one(vehicle: VehicleParameters, settings: GrowthSettings, probe: dict[str, Any]) -> dict[str, float]:
    kind = probe["probe"]
    if kind == "linear":
        linear = stability_at(vehicle.replace(diameter=probe["diameter_m"]), kmh_to_ms(probe["speed_kmh"]))
        values = {"f2_hz": float(linear.frequency_hz), "growth_rate_per_s": float(linear.growth_rate)}
        # every mode of the coupled model (one of each conjugate pair, by modulus): the vertical
        # car body, frame and wheelset modes carry the terms the lateral pair hardly feels
        modes = sorted((e for e in linear.eigenvalues if e.imag >= 0.0), key=abs)
        for i, mode in enumerate(modes):
            values[f"mode_abs_per_s[{i}]"] = float(abs(mode))
            values[f"mode_re_per_s[{i}]"] = float(mode.real)
        return values
    if kind == "band":
        band = hopf_band(vehicle)
        if band is None:
            return {"lower_kmh": math.nan, "upper_kmh": math.nan, "peak_growth_rate_per_s": math.nan}
        return {
            "lower_kmh": float(band.lower_kmh),
            "upper_kmh": float(band.upper_kmh),
            "peak_growth_rate_per_s": float(band.peak_growth_rate),
        }
    if kind in ("growth", "fast_growth"):
        args = (vehicle, kmh_to_ms(probe["speed_kmh"]), probe["diameter_m"], probe["order"])
        law = replace(settings, wear_law=probe["wear_law"])
        if kind == "growth":
            point = measure_growth(*args, law, family=probe["family"], use_cache=False)
        else:
            from .fastgrowth import fast_growth  # the fast atlas's own solver (its fallback: these settings)

            point = fast_growth(*args, family=probe["family"], growth_settings=law, use_cache=False)
        return {
            "order_ratio": float(point.order_ratio),
            "efolds_per_mm": float(point.efolds_per_mm),
            "phase_rad_per_mm": float(point.phase_rad_per_mm),
            "seed_free_um_per_mm": float(point.seed_free_um_per_mm),
        }
    if kind == "cycle":
        from ..analysis.timedomain import simulate  # numba: loaded when the probe runs, not at import

        run = simulate(vehicle, kmh_to_ms(probe["speed_kmh"]), probe["duration_s"])
        window = run.t >= run.t[-1] - _CYCLE_WINDOW_S
        y = run.states[window, YW]
        return {"amplitude_m": 0.5 * float(y.max() - y.min()), "min_fz_n": float(run.min_fz)}
    raise InputError(f"unknown fingerprint probe {kind!r}")


def measure_probes(
    vehicle: VehicleParameters, settings: GrowthSettings, probes: Sequence[dict[str, Any]]
) -> list[dict[str, Any]]:
    """Each probe of ``probes`` with its ``values`` measured by this code.

    Parameters
    ----------
    vehicle : VehicleParameters
        The atlas's parameter set.
    settings : GrowthSettings
        The atlas's growth settings (the wear law is each growth probe's own).
    probes : sequence of dict
        From :func:`plan_probes` or a stored fingerprint (their ``values`` are ignored).

    Returns
    -------
    list of dict
        Copies of the probes with ``values``: quantity name -> value, in the units of the name.
    """
    out = []
    for probe in probes:
        spec = {key: value for key, value in probe.items() if key != "values"}
        out.append({**spec, "values": _measure_one(vehicle, settings, spec)})
    return out


def _label(probe: dict[str, Any]) -> str:
    spec = {key: value for key, value in probe.items() if key not in ("probe", "values", "diameter_m")}
    return f"{probe['probe']}({', '.join(f'{k}={v}' for k, v in spec.items())})"


def allowance(quantity: str, recorded: float, tolerances: dict[str, Any] | None = None) -> float:
    """The change of ``quantity`` from its ``recorded`` value that still passes: atol + rtol |recorded|.

    ``tolerances`` are those a fingerprint states (quantity -> ``{"rtol": .., "atol": ..}``), else
    :data:`TOLERANCES`; an indexed quantity (``mode_abs_per_s[3]``) takes its name's.
    """
    name = quantity.split("[")[0]
    stated = (tolerances or {}).get(name)
    rtol, atol = (stated["rtol"], stated["atol"]) if stated else TOLERANCES[name]
    return atol + rtol * abs(recorded)


def _differs(quantity: str, recorded: float, new: float, tolerances: dict[str, Any] | None = None) -> bool:
    if math.isnan(recorded) or math.isnan(new):
        return math.isnan(recorded) != math.isnan(new)
    return abs(new - recorded) > allowance(quantity, recorded, tolerances)


def compare_probes(
    recorded: Sequence[dict[str, Any]], measured: Sequence[dict[str, Any]], tolerances: dict[str, Any] | None = None
) -> list[str]:
    """Every probed quantity of ``measured`` outside its tolerance of ``recorded``, as one line each.

    Parameters
    ----------
    recorded, measured : sequence of dict
        The same probes (in the same order), with ``values``.
    tolerances : dict, optional
        Quantity -> ``{"rtol": .., "atol": ..}`` as a fingerprint states them (default
        :data:`TOLERANCES`).

    Returns
    -------
    list of str
        Empty when every quantity passes (:data:`TOLERANCES`).
    """
    problems = []
    for old, new in zip(recorded, measured, strict=True):
        for quantity, value in old["values"].items():
            got = new["values"][quantity]
            if _differs(quantity, float(value), float(got), tolerances):
                problems.append(f"{_label(old)} {quantity} = {got!r}, recorded {value!r}")
    return problems


def compare_with_table(probes: Sequence[dict[str, Any]], table: pd.DataFrame) -> list[str]:
    """Where the probes coincide with atlas points, the stored values they do not reproduce.

    Growth probes are compared with their row (n, e-folds per mm, phase drift, seed-free
    accumulation; the diameter to 1e-9 mm), linear probes at the reference diameter with the
    ``model_frequency_hz`` of their grid speed, each within :data:`TOLERANCES`.

    Parameters
    ----------
    probes : sequence of dict
        Measured probes (:func:`measure_probes`).
    table : pandas.DataFrame
        The atlas's growth table (:data:`~wheelmaint.atlas.store.GROWTH_COLUMNS`).

    Returns
    -------
    list of str
        One line per disagreement (a probe point missing from the table counts as one).
    """
    problems = []
    for probe in probes:
        if probe["probe"] in ("growth", "fast_growth"):
            rows = table[
                (table["speed_kmh"] == probe["speed_kmh"])
                & (table["wear_law"] == probe["wear_law"])
                & (table["family"] == probe["family"])
                & (table["coincident"] == int(probe["coincident"]))
                & (table["nominal_detuning"] == probe["nominal_detuning"])
            ]
            if len(rows) != 1:
                problems.append(f"{_label(probe)} is not a point of the atlas")
                continue
            row = rows.iloc[0]
            if int(row["order"]) != probe["order"] or abs(row["diameter_mm"] - probe["diameter_m"] * 1e3) > 1e-9:
                problems.append(
                    f"{_label(probe)} lies at order {probe['order']}, D = {probe['diameter_m'] * 1e3!r} mm; "
                    f"the atlas point at order {row['order']}, D = {row['diameter_mm']!r} mm"
                )
            for quantity, value in probe["values"].items():
                stored = float(row[quantity]) if row[quantity] is not None else math.nan
                if _differs(quantity, stored, float(value)):
                    problems.append(f"{_label(probe)} {quantity} = {value!r}, the atlas holds {stored!r}")
        elif probe["probe"] == "linear":
            rows = table[table["speed_kmh"] == probe["speed_kmh"]]
            if len(rows):
                stored = float(rows["model_frequency_hz"].iloc[0])
                if _differs("f2_hz", stored, probe["values"]["f2_hz"]):
                    problems.append(f"{_label(probe)} f2_hz = {probe['values']['f2_hz']!r}, the atlas holds {stored!r}")
    return problems


# --- the verdict at load ------------------------------------------------------------------------

#: Verdicts of this process, by the same key as the on-disk cache.
_VERDICTS: dict[str, str | None] = {}


def _verdict_key(version: str, vehicle_digest: str, fingerprint: dict[str, Any]) -> str:
    payload = {"model_version": version, "vehicle": vehicle_digest, "fingerprint": fingerprint}
    text = json.dumps(payload, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:24]


def _known_verdict(meta: dict[str, Any], vehicle_digest: str) -> tuple[bool, str | None, str]:
    """(known, problem, why) without running the probe: ``known`` is False when only a probe run can tell."""
    version = model_version()
    built = str(meta.get("model_version"))
    if built == version:
        return True, None, "built by this code"
    fingerprint = meta.get("fingerprint")
    if not fingerprint:
        refused = (
            f"it was built by model version {built}, this wheelmaint is {version}, and it holds no fingerprint: "
            "record one with `wheelmaint atlas fingerprint` or rebuild it with `wheelmaint atlas build`"
        )
        return True, refused, "no fingerprint"
    if version in fingerprint.get("verified_model_versions", []):
        return True, None, "fingerprint verified with this code when recorded"
    key = _verdict_key(version, vehicle_digest, fingerprint)
    if key not in _VERDICTS:
        try:
            _VERDICTS[key] = json.loads((cache_dir() / "fingerprint" / f"{key}.json").read_text())["problem"]
        except (OSError, ValueError, KeyError, TypeError):
            return False, None, "not yet checked with this code"
    cached = _VERDICTS[key]
    return True, cached, "fingerprint reproduced by this code" if cached is None else "fingerprint NOT reproduced"


def fingerprint_problem(meta: dict[str, Any], vehicle: VehicleParameters) -> str | None:
    """Why this code may not serve an atlas with provenance ``meta``, or None when it may.

    The atlas is valid when this code's syntax tree hash (:func:`model_version`) is the one that
    built it or one its fingerprint was verified with; otherwise when this code reproduces its
    fingerprint, a verdict computed once (under 30 s on one core) and cached by (syntax tree hash,
    parameter set, fingerprint) in ``cache_dir()/fingerprint``.

    Parameters
    ----------
    meta : dict
        The atlas's provenance.
    vehicle : VehicleParameters
        The parameter set the atlas was built for (its digest already checked).

    Returns
    -------
    str or None
        One line saying why not (ending with what to do), or None.
    """
    known, problem, _ = _known_verdict(meta, vehicle.digest())
    if known:
        return problem
    version = model_version()
    fingerprint = meta["fingerprint"]
    measured = measure_probes(vehicle, GrowthSettings(**meta["settings"]), fingerprint["probes"])
    problems = compare_probes(fingerprint["probes"], measured, fingerprint.get("tolerances"))
    if problems:
        problem = (
            f"this wheelmaint (model version {version}) does not reproduce the atlas's fingerprint "
            f"({len(problems)} probe value(s), first: {problems[0]}): rebuild it with `wheelmaint atlas build`"
        )
    key = _verdict_key(version, vehicle.digest(), fingerprint)
    _VERDICTS[key] = problem
    from ..io.atomic import atomic_write_text

    try:
        atomic_write_text(
            cache_dir() / "fingerprint" / f"{key}.json", json.dumps({"problem": problem, "model_version": version})
        )
    except OSError:
        pass  # a read-only cache only costs a probe run per process
    return problem


def fingerprint_summary(meta: dict[str, Any]) -> dict[str, Any] | None:
    """The fingerprint of an atlas in brief, and what is known of its verdict for this code (no probe run).

    Returns None for an atlas without a fingerprint. ``valid_for_this_wheelmaint`` is True, False
    or None (not yet checked: the first use runs the probe).
    """
    fingerprint = meta.get("fingerprint")
    if not fingerprint:
        return None
    known, problem, why = _known_verdict(meta, str(meta.get("parameter_set_hash")))
    return {
        "probes": len(fingerprint["probes"]),
        "values": sum(len(p["values"]) for p in fingerprint["probes"]),
        "recorded_with": fingerprint.get("recorded_with"),
        "verified_model_versions": fingerprint.get("verified_model_versions", []),
        "valid_for_this_wheelmaint": (problem is None) if known else None,
        "verdict": why,
    }
