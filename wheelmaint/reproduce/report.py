"""The report of a reproduction run: ``report_template.md`` filled with the run's values, as Markdown, and the
same Markdown as one self-contained HTML page (figures embedded as base64 PNG, so it opens offline).

The template's rules are in its header comment: ``${name}`` placeholders (string.Template) and blocks
that contain ``{law}``, written once per wear law. :func:`report_values` computes every value the template
names; :func:`markdown_to_html` knows the Markdown the template uses: headings, paragraphs, bullets,
tables, fenced code, figures (an image line and its caption), **bold**, *italic*, `code` and links.
"""

from __future__ import annotations

import base64
import html
import math
import os
import platform
import re
import sys
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from string import Template

import numpy as np
import pandas as pd

from ..analysis.timedomain import SETTLING_E_FOLDS
from ..model.kinematics import rotation_frequency_hz
from ..report.parameters import parameter_rows
from ..units import kmh_to_ms, speed_from_beta
from ..wear.evolution import MAX_REPORTED_ORDER, WearSettings
from .claims import AGREES, CAUSES, DIFFERS, verdict_under
from .findings import seeded_grew
from .jobs import StageOutcome
from .measure import BIFURCATION_CYCLE, KICK_FRACTION, SPECTRUM_WINDOW_S, Measurements, WearStudy
from .plan import (
    COHERENCE_THRESHOLD,
    COHERENCE_WINDOW_REVOLUTIONS,
    GROWTH_INDEX_THRESHOLD,
    POLYGON_MIN_ORDER,
    SEEDED_GROWTH_THRESHOLD,
    THRESHOLDS,
)
from .tables import (
    implied_frequencies,
    mean_implied_frequency_hz,
    model_speeds_table,
    paper_speeds_table,
    risky_diameters_mm,
    two_stage_table,
)

__all__ = [
    "TEMPLATE_FILE",
    "FIGURE_PATTERN",
    "RunInfo",
    "render_template",
    "report_values",
    "markdown_table",
    "markdown_to_html",
    "package_versions",
]

TEMPLATE_FILE = Path(__file__).with_name("report_template.md")
#: How report.md references a figure; the test reads it back.
FIGURE_PATTERN = re.compile(r"!\[[^\]]*\]\(([^)]+\.png)\)")
LAW = "{law}"


@dataclass(frozen=True)
class RunInfo:
    """How the run went: mode, workers, wall times per part [s], load averages before and after."""

    title: str
    workers: int
    elapsed_s: float
    timings: list[tuple[str, float]]
    load_average: tuple[float, float]


# --- the template -------------------------------------------------------------------------------


def render_template(values: Mapping[str, str], laws: tuple[str, ...], template: str | None = None) -> str:
    """The report's Markdown: the template without its header comment, each run of consecutive blocks that contain
    {law} once per law, values filled."""
    text = TEMPLATE_FILE.read_text(encoding="utf-8") if template is None else template
    text = re.sub(r"\A\s*<!--.*?-->\s*", "", text, flags=re.DOTALL)
    blocks: list[str] = []
    run: list[str] = []  # consecutive blocks that name {law}
    for block in [*re.split(r"\n\s*\n", text.strip()), ""]:
        if LAW in block:
            run.append(block)
            continue
        blocks += [b.replace(LAW, law) for law in laws for b in run] + ([block] if block else [])
        run = []
    return Template("\n\n".join(blocks)).substitute(values).rstrip("\n") + "\n"


def _cell(value) -> str:
    if isinstance(value, float | np.floating):
        return f"{value:.6g}"
    return str(value)


def markdown_table(frame: pd.DataFrame) -> str:
    """A DataFrame as a Markdown table (floats to 6 significant digits)."""

    def esc(value) -> str:
        return _cell(value).replace("|", "\\|").replace("\n", " ")

    lines = [
        "| " + " | ".join(esc(c) for c in frame.columns) + " |",
        "|" + "|".join("---" for _ in frame.columns) + "|",
    ]
    lines += ["| " + " | ".join(esc(v) for v in row) + " |" for row in frame.itertuples(index=False)]
    return "\n".join(lines)


# --- the values of one run ----------------------------------------------------------------------


def report_values(m: Measurements, table: pd.DataFrame, run: RunInfo) -> dict[str, str]:
    """Every ${name} of the template, computed from the run's measurements and its claims table."""
    values = {
        **_summary_values(m, table, run),
        **_law_values(m),
        **_claim_tables(m, table),
        **_vibration_values(m),
        **_wear_values(m),
        **_parameter_study_values(m),
        **_section5_values(m),
        **_appendix_values(m, run),
    }
    for law in m.laws:
        values[f"fig9_paper_table_{law}"] = markdown_table(paper_speeds_table(m, law).round(4))
        values[f"fig9_model_table_{law}"] = markdown_table(model_speeds_table(m, law).round(5))
        values[f"fig10_table_{law}"] = markdown_table(two_stage_table(m, law).round(5))
    return values


def _summary_values(m: Measurements, table: pd.DataFrame, run: RunInfo) -> dict[str, str]:
    counts = []
    for law in m.laws:
        verdicts = verdict_under(table, law)
        headline = " (headline)" if law == m.headline_law else ""
        agree, differ = int((verdicts == AGREES).sum()), int((verdicts == DIFFERS).sum())
        built = int(((verdicts == AGREES) & (table["by_construction"] == "yes")).sum())
        counts.append(
            f"wear law '{law}'{headline}: **{agree} agree, {differ} differ** ({built} of the agreeing by construction)"
        )
    changed = _law_dependent_verdicts(m, table)
    return {
        "title": run.title,
        "claim_count": f"{len(table)}",
        "verdict_counts": "; ".join(counts),
        "law_dependent_count": f"{int((table['depends_on_wear_law'] == 'yes').sum())}",
        "law_changed_count": f"{len(changed)}",
        "mode": "quick (coarser grids, fewer wear revolutions)" if m.plan.quick else "full",
        "workers": f"{run.workers}",
        "elapsed_s": f"{run.elapsed_s:.0f}",
        "elapsed_min": f"{run.elapsed_s / 60:.1f}",
        "vehicle": m.vehicle.name,
        "vehicle_hash": m.vehicle.digest(),
        "vehicle_origin": m.vehicle.origin or "preset",
        "headline_law": m.headline_law,
        "law_differences": _law_differences(m, changed),
        "disagreements": _disagreements(table),
    }


def _law_dependent_verdicts(m: Measurements, table: pd.DataFrame) -> pd.DataFrame:
    verdicts = table[[f"verdict_{law}" for law in m.laws]]
    return table[(table["depends_on_wear_law"] == "yes") & (verdicts.nunique(axis=1) > 1)]


def _law_differences(m: Measurements, changed: pd.DataFrame) -> str:
    if changed.empty:
        return "None: every claim has the same verdict under " + " and ".join(f"'{law}'" for law in m.laws) + "."
    return "\n".join(
        f"- {row['claim']} ({row['figure']}). Paper: {row['paper']}. "
        + " ".join(f"**{law}**: {row[f'verdict_{law}']}, {row[f'wheelmaint_{law}']}." for law in m.laws)
        for _, row in changed.iterrows()
    )


def _disagreements(table: pd.DataFrame) -> str:
    differing = table[table["verdict"] == DIFFERS]
    if differing.empty:
        return "Nowhere: every claim tested agrees."
    parts = []
    for cause, heading in CAUSES.items():
        rows = differing[differing["cause_if_differs"] == cause]
        if len(rows):
            bullets = [
                f"- {r['claim']} ({r['figure']}). Paper: {r['paper']}. wheelmaint: {r['wheelmaint']}."
                + (f" Why: {r['note']}." if r["note"] else "")
                for _, r in rows.iterrows()
            ]
            parts.append(f"**{heading}** ({len(rows)}):\n\n" + "\n".join(bullets))
    return "\n\n".join(parts)


def _law_columns(m: Measurements, table: pd.DataFrame) -> pd.DataFrame:
    """claim, paper, then wheelmaint's value and verdict per wear law (headline first)."""
    depends = table["depends_on_wear_law"] == "yes"
    frame = table[["claim", "paper"]].copy()
    frame["claim"] = frame["claim"].where(table["by_construction"] != "yes", frame["claim"] + " [by construction]")
    for law in m.laws:
        if law == m.headline_law:
            frame[f"wheelmaint [{law}]"], frame[f"verdict [{law}]"] = table["wheelmaint"], table["verdict"]
        else:
            frame[f"wheelmaint [{law}]"] = table[f"wheelmaint_{law}"].where(
                depends, "(does not depend on the wear law)"
            )
            frame[f"verdict [{law}]"] = table[f"verdict_{law}"].where(depends, "-")
    return frame


def _claim_tables(m: Measurements, table: pd.DataFrame) -> dict[str, str]:
    """The main claims table and one table per report section (${claims_<section>})."""
    main = _law_columns(m, table)
    main.insert(0, "figure", table["figure"])
    main.insert(3, "criterion", table["criterion"])
    main["note"] = table["note"]
    values = {"claims_table": markdown_table(main)}
    caption = "*Claims tested in this section, under each wear law [in brackets] (notes in the main table)*\n\n"
    for section, rows in table.groupby("section", sort=False):
        values[f"claims_{section}"] = caption + markdown_table(_law_columns(m, rows))
    return values


def _law_values(m: Measurements) -> dict[str, str]:
    """What this run found at the model's integer speeds and at the paper's non-integer n, per wear law."""
    runs = list(enumerate(m.plan.model_orders))
    integer = [i for i, n in runs if float(n).is_integer()]
    other = [i for i, n in runs if not float(n).is_integer()]
    values = {
        "integer_orders": ", ".join(f"{m.plan.model_orders[i]:g}" for i in integer),
        "half_orders": ", ".join(f"{m.plan.model_orders[i]:g}" for i in other),
    }
    for law in m.laws:
        outcomes = m.wear[law].model_speeds
        values[f"leading_orders_{law}"] = ", ".join(f"{outcomes[i].leading_order()}" for i in integer)
        values[f"half_integer_2n_{law}"] = _order_2n_summary(m.wear[law], [outcomes[i] for i in other])
    return values


def _order_2n_summary(study: WearStudy, outcomes: list[StageOutcome]) -> str:
    """Seeded growth of the order nearest 2n at each of the paper's non-integer n, and which of them grew."""
    points = [study.seeded_at(o.speed_kmh, int(round(2 * o.n)), 2) for o in outcomes if 2 * o.n <= MAX_REPORTED_ORDER]
    grown = [p.order for p in points if seeded_grew(p)]
    return (
        "the order nearest 2n, "
        + ", ".join(f"{p.order} at 2n - m = {p.detuning:+.3f}" for p in points)
        + ", grows at "
        + ", ".join(f"{p.efolds_per_mm:+.1f}" for p in points)
        + f" e-folds per mm (seeded; {'grown: ' + ', '.join(map(str, grown)) if grown else 'none grown'})"
    )


def _vibration_values(m: Measurements) -> dict[str, str]:
    band = m.band
    return {
        "band_lower_beta": f"{band.lower_beta:.4f}",
        "band_upper_beta": f"{band.upper_beta:.4f}",
        "band_lower_kmh": f"{band.lower_kmh:.1f}",
        "band_upper_kmh": f"{band.upper_kmh:.1f}",
        "p0_kN": f"{m.vehicle.p0 / 1e3:g}",
        "damping_ratio": f"{m.damping_ratio:.5f}",
        "kick_fraction": f"{KICK_FRACTION:g}",
        "settling_e_folds": f"{SETTLING_E_FOLDS:g}",
        "bifurcation_max_s": f"{BIFURCATION_CYCLE['max_duration_s']:g}",
        "bifurcation_window_s": f"{BIFURCATION_CYCLE['window_s']:g}",
        "edge_offsets": ", ".join(f"{d:g}" for d in m.plan.edge_offsets_kmh),
        "spectrum_window_s": f"{SPECTRUM_WINDOW_S:g}",
        "f2_peak": f"{band.frequency_at_peak_hz:.3f}",
    }


def _wear_values(m: Measurements) -> dict[str, str]:
    plan, s, defaults = m.plan, m.wear[m.headline_law].settings, WearSettings()
    outside = [b for b in plan.wear_betas if not m.band.contains_ms(speed_from_beta(b))]
    runs = zip(plan.wear_betas, m.wear[m.headline_law].against_speed, strict=True)
    forced = [(b, o) for b, o in runs if b in outside]
    forced_indices = "; ".join(
        f"beta {b:g}: " + ", ".join(f"order {k}: {o.index(k):+.2g}" for k in (1, int(m.vehicle.n0))) for b, o in forced
    )
    window = min(COHERENCE_WINDOW_REVOLUTIONS, plan.revolutions)
    return {
        "wear_betas_in_band": ", ".join(f"{b:g}" for b in plan.wear_betas if b not in outside),
        "wear_betas_outside": ", ".join(f"{b:g}" for b in outside),
        "wear_rate": f"{s.wear_rate_mm_per_10k_km:g}",
        "acceleration": f"{s.acceleration:g}",
        "revolutions": f"{plan.revolutions}",
        "filter_order": f"{s.filter_max_order}",
        "profile_points": f"{s.profile_points}",
        "time_step_s": f"{s.time_step_s:g}",
        "default_profile_points": f"{defaults.profile_points}",
        "default_time_step_s": f"{defaults.time_step_s:g}",
        "coherence_revolutions": f"{window}",
        "coherence_threshold": f"{COHERENCE_THRESHOLD:g}",
        "detuned_coherence": f"{1.0 / (window * math.sin(math.pi * 0.1)):.3f}",
        "growth_index_threshold": f"{GROWTH_INDEX_THRESHOLD:g}",
        "seeded_growth_threshold": f"{SEEDED_GROWTH_THRESHOLD:g}",
        "seeded_max_revolutions": f"{plan.seeded_max_revolutions}",
        "forced_indices": forced_indices,
        "forced_beta": ", ".join(f"{b:g}" for b in outside),
        "polygon_min_order": f"{POLYGON_MIN_ORDER}",
        "max_order": f"{MAX_REPORTED_ORDER}",
        "initial_order": f"{int(m.vehicle.n0)}",
    }


def _range(values) -> str:
    return f"{min(values):g}-{max(values):g}"


def _parameter_study_values(m: Measurements) -> dict[str, str]:
    plan, c = m.plan, m.calibrated
    targets = (m.vehicle.header.get("calibration") or {}).get("targets") or {}
    lo, hi, _ = plan.ky_scan_MN
    return {
        "parameter_beta": f"{plan.parameter_beta:g}",
        "cy_paper_range": _range(plan.cy_paper_kNs),
        "cy_calibrated": f"{c['cy']:.2f}",
        "cy_critical": f"{m.critical_cy_kNs:.2f}",
        "ky_paper_range": _range(plan.ky_paper_MN),
        "ky_calibrated": f"{c['ky']:.0f}",
        "f2_target": f"{targets.get('fixed_frequency_hz', m.band.frequency_at_peak_hz):g}",
        "ky_scan_range": f"{lo:g} - {hi:g}",
        **{f"{key}_calibrated": f"{c[key]:g}" for key in ("k1", "c1", "kr", "cr")},
    }


def _section5_values(m: Measurements) -> dict[str, str]:
    plan, vehicle = m.plan, m.vehicle
    implied = implied_frequencies(m)
    f300, v300 = m.f2_at[plan.life_speed_kmh], kmh_to_ms(plan.life_speed_kmh)
    cos_psi = math.cos(vehicle.psi)
    lines = [
        "Eq. 20: f1 = v / (pi D), n = f2 / f1 = f2 pi D / v, so an integer n = m at speed v and diameter D "
        "implies f2 = m v / (pi D). (The model's f1 = v / (pi D cos psi); cos psi = "
        f"{cos_psi:.8f} changes nothing at this precision: f1 = {rotation_frequency_hz(vehicle, v300):.4f} Hz "
        f"at {plan.life_speed_kmh:g} km/h against v / (pi D) = {v300 / (math.pi * vehicle.diameter):.4f} Hz.)",
        "",
    ]
    for row in implied.itertuples():
        lines.append(
            f"{row.source}: f = {row.order} x {kmh_to_ms(row.speed_kmh):.4f} m/s / (pi x "
            f"{row.diameter_mm / 1e3:.4f} m) = {row.implied_f_hz:.1f} Hz"
        )
    orders = " and ".join(f"{k}" for k in plan.life_orders)
    lines += [
        "",
        f"The model's f2 at {plan.life_speed_kmh:g} km/h (simulated limit cycle) is {f300:.3f} Hz, so the centres of "
        f"orders {orders} at {plan.life_speed_kmh:g} km/h are D_m = m v / (pi f2 cos psi):",
    ]
    centres = risky_diameters_mm(m)
    for k, d_paper in zip(plan.life_orders, plan.life_paper_diameters_mm, strict=True):
        lines.append(
            f"  D_{k} = {k} x {v300:.4f} / (pi x {f300:.3f} x {cos_psi:.6f}) = {centres[k]:.1f} mm "
            f"(paper: {d_paper} mm)"
        )
    return {
        "section5_arithmetic": "\n".join(lines),
        "section5_table": markdown_table(implied),
        "implied_f2": f"{mean_implied_frequency_hz(m):.1f}",
        "frequency_iterations": f"{plan.frequency_iterations}",
        "paper_paths": "; ".join(f"{v1:g} -> {v2:g} km/h" for v1, v2 in m.paper_paths),
        "model_paths": " and ".join(
            f"{plan.stage_first_order:g} -> {n:g} ({v1:.2f} -> {v2:.2f} km/h)"
            for (v1, v2), n in zip(m.model_paths, plan.stage_second_orders, strict=True)
        ),
    }


def _appendix_values(m: Measurements, run: RunInfo) -> dict[str, str]:
    vehicle, plan = m.vehicle, m.plan
    rows = [
        {"parameter (unit in name)": r["key"], "value": r["value"], "source": r["source"], "note": r["note"]}
        for r in parameter_rows(vehicle)
    ]
    s = m.wear[m.headline_law].settings
    settings = [
        ("mode", "quick" if plan.quick else "full"),
        ("wear laws (headline first)", ", ".join(m.laws)),
        ("wear revolutions per stage", plan.revolutions),
        ("bifurcation speeds (Fig. 4a)", f"{len(plan.bifurcation_betas)}, beta {_range(plan.bifurcation_betas)}"),
        ("parameter studies at beta", plan.parameter_beta),
        ("cy grid points (+ the paper's values)", plan.cy_sweep_points),
        ("ky grid points (+ the paper's range)", plan.ky_sweep_points),
        ("wear settings (headline law)", s),
        ("coherence window (first revolutions of a stage)", COHERENCE_WINDOW_REVOLUTIONS),
        ("seeded growth: most revolutions per run", plan.seeded_max_revolutions),
        *THRESHOLDS.items(),
    ]
    timing = [{"part": label, "wall_s": round(t, 1)} for label, t in run.timings]
    timing.append({"part": "total, up to writing the report", "wall_s": round(run.elapsed_s, 1)})
    return {
        "calibration_text": _calibration_text(vehicle),
        "parameter_table": markdown_table(pd.DataFrame(rows)),
        "settings_table": markdown_table(pd.DataFrame(settings, columns=["setting", "value"]).astype(str)),
        "versions_table": markdown_table(package_versions()),
        "cpu_count": f"{os.cpu_count()}",
        "load_before": f"{run.load_average[0]:.1f}",
        "load_after": f"{run.load_average[1]:.1f}",
        "timing_table": markdown_table(pd.DataFrame(timing)),
    }


def _calibration_text(vehicle) -> str:
    calibration = vehicle.header.get("calibration") or {}
    if not calibration:
        return "The parameter set names no calibration."
    targets = ", ".join(f"{k} = {v}" for k, v in (calibration.get("targets") or {}).items())
    achieved = ", ".join(f"{k} = {v}" for k, v in (calibration.get("achieved") or {}).items())
    return (
        f"Calibrated entries were produced by `{calibration.get('produced_by', 'wheelmaint calibrate')}`: targets "
        f"{targets}; achieved {achieved}. ky sets f2 (the lateral mode, f2 ~ sqrt(ky/my)/2pi); cy and the yaw angle "
        "psi set the two band edges (cy the width through cy / sigma1, psi the position through tan(psi) / vs). The "
        "paper gives none of ky, cy in a form consistent with its f2 and band, so these are calibrated, not taken "
        "from it (see the ky rows of Figure 6)."
    )


def package_versions() -> pd.DataFrame:
    """Versions of Python, wheelmaint and the packages the run used."""
    from importlib import metadata

    rows = [
        {"package": "python", "version": sys.version.split()[0]},
        {"package": "platform", "version": platform.platform()},
    ]
    for name in (
        "wheelmaint",
        "numpy",
        "scipy",
        "pandas",
        "numba",
        "llvmlite",
        "matplotlib",
        "typer",
        "rich",
        "PyYAML",
    ):
        try:
            version = metadata.version(name)
        except metadata.PackageNotFoundError:
            version = "not installed"
        rows.append({"package": name, "version": version})
    return pd.DataFrame(rows)


# --- Markdown to HTML ---------------------------------------------------------------------------

_CSS = """
body { font-family: system-ui, sans-serif; max-width: 1200px; margin: 2em auto; padding: 0 1em; color: #222; }
table { border-collapse: collapse; margin: 0.6em 0 1.2em; font-size: 0.86em; }
th, td { border: 1px solid #bbb; padding: 3px 6px; vertical-align: top; text-align: left; }
th { background: #eee; }
td.agrees { background: #e3f4e3; } td.differs { background: #fbe3e0; font-weight: 600; }
img { max-width: 100%; border: 1px solid #ddd; }
pre { background: #f6f6f6; padding: 0.7em; overflow-x: auto; font-size: 0.85em; }
figcaption { font-size: 0.9em; margin-bottom: 1.5em; }
"""


def _inline(text: str) -> str:
    """Escape text for HTML and render **bold**, *italic*, `code` and [links](href)."""
    out = html.escape(text)
    out = re.sub(r"`(.+?)`", r"<code>\1</code>", out)
    out = re.sub(r"\*\*(.+?)\*\*", r"<strong>\1</strong>", out)
    out = re.sub(r"(?<![*\w])\*(?=\S)(.+?)(?<=\S)\*(?![*\w])", r"<em>\1</em>", out)
    return re.sub(r"\[([^\]]+)\]\(([^)\s]+)\)", r'<a href="\2">\1</a>', out)


def _table_cells(line: str) -> list[str]:
    cells = re.split(r"(?<!\\)\|", line.strip().strip("|"))
    return [c.strip().replace("\\|", "|") for c in cells]


def _html_table(lines: list[str]) -> str:
    head = "".join(f"<th>{_inline(c)}</th>" for c in _table_cells(lines[0]))
    rows = []
    for line in lines[2:]:
        cells = "".join(
            f'<td class="{c}">{c}</td>' if c in (AGREES, DIFFERS) else f"<td>{_inline(c)}</td>"
            for c in _table_cells(line)
        )
        rows.append(f"<tr>{cells}</tr>")
    return f"<table><thead><tr>{head}</tr></thead><tbody>{''.join(rows)}</tbody></table>"


def _html_bullets(lines: list[str]) -> str:
    items: list[str] = []
    for line in lines:
        if line.startswith("- "):
            items.append(line[2:])
        else:
            items[-1] += " " + line.strip()
    return "<ul>" + "".join(f"<li>{_inline(item)}</li>" for item in items) + "</ul>"


def _html_figure(lines: list[str], read_bytes: Callable[[str], bytes]) -> str:
    match = re.match(r"!\[([^\]]*)\]\(([^)]+)\)", lines[0])
    assert match is not None, lines[0]  # called for a block that starts with "![" (our own template)
    alt, png = match.group(1), match.group(2)
    data = base64.b64encode(read_bytes(png)).decode("ascii")
    caption = " ".join(line.strip() for line in lines[1:])
    return (
        f'<figure><img alt="{html.escape(alt)}" src="data:image/png;base64,{data}">'
        f"<figcaption>{_inline(caption)}</figcaption></figure>"
    )


def _blocks(markdown: str) -> list[list[str]]:
    """The Markdown's blocks (fenced code kept whole, blank lines and all)."""
    blocks: list[list[str]] = []
    current: list[str] = []
    fenced = False
    for line in markdown.split("\n"):
        if line.startswith("```"):
            fenced = not fenced
        if not line.strip() and not fenced:
            if current:
                blocks.append(current)
            current = []
        else:
            current.append(line)
    return blocks + ([current] if current else [])


def markdown_to_html(markdown: str, read_bytes: Callable[[str], bytes]) -> str:
    """The report's Markdown as one HTML page; ``read_bytes(name)`` gives a figure's PNG to embed."""
    title = markdown.split("\n", 1)[0].lstrip("# ").strip()
    out = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        f"<title>{html.escape(title)}</title><style>{_CSS}</style></head><body>",
    ]
    for lines in _blocks(markdown):
        first = lines[0]
        if first.startswith("```"):
            out.append(f"<pre>{html.escape(chr(10).join(lines[1:-1]))}</pre>")
        elif first.startswith("#"):
            level = len(first) - len(first.lstrip("#"))
            out.append(f"<h{level}>{_inline(first[level:].strip())}</h{level}>")
        elif first.startswith("|"):
            out.append(_html_table(lines))
        elif first.startswith("- "):
            out.append(_html_bullets(lines))
        elif first.startswith("!["):
            out.append(_html_figure(lines, read_bytes))
        else:
            out.append(f"<p>{_inline(' '.join(line.strip() for line in lines))}</p>")
    out.append("</body></html>")
    return "\n".join(out) + "\n"
