"""The regime map: where, over the delay bound h_max, a risk design beats its neutral twin.
Paired Δ(risk - neutral) over the delay study's scenarios, with 95 % CIs, for each risk
formulation whose designs the run has; figures/regime-map.png, its CSV and one paragraph."""
import math

import matplotlib.pyplot as plt
import numpy as np

from .figures import Figure, save_figure
from .inputs import NotRun, study
from .paired import confidence_interval, paired_delta
from .paper import LEVEL_AXIS
from .tables import table_margins
from .words import NOISE, fmt

# Formulation -> its (risk, neutral) pairs: statistics of ξ' that follow the gain while
# training (the shipped designs) and statistics fixed offline at the start gain (the paper's);
# the -h0.2 designs took their statistics at delays U[0, 0.2 s] instead of 0.1 s.
FORMULATIONS = {
    "gain-following statistics": (("VSC-Risk", "VSC"), ("SG-Risk", "SG"),
                                  ("VSC-Risk-h0.2", "VSC")),
    "offline statistics": (("VSC-Risk-offline", "VSC"), ("SG-Risk-offline", "SG"),
                           ("VSC-Risk-offline-h0.2", "VSC")),
}
# (metric, statistic, label): the panels, left to right. "lost" is the rate of runs that
# lost synchronism, over every scenario; the others are over the scenarios both completed.
PANELS = (("objective", "mean", "mean objective"), ("objective", "std", "std of the objective"),
          ("objective", "max", "max objective"), ("msfd_coi_hz2", "mean", "mean MSFD (COI)"),
          ("lost", "rate", "lost-synchronism rate"))
HEADER = ["formulation", "risk", "neutral", "h_max_s", "metric", "stat", "risk_value",
          "neutral_value", "delta", "ci_low", "ci_high", "pairs", "method", "relative_pct",
          "relative_low_pct", "relative_high_pct"]


def lost_rates(delay, level, risk, neutral):
    """(rate of risk, rate of neutral, Δ, CI low, CI high, pairs): the lost-synchronism
    indicator on the scenarios both ran, its Δ by a paired t interval."""
    lost = {d: {r["scenario"]: float(r["lost_synchronism"]) for r in delay.groups[(level, d)]}
            for d in (risk, neutral)}
    common = [s for s in lost[risk] if s in lost[neutral]]
    x = np.array([lost[risk][s] for s in common])
    y = np.array([lost[neutral][s] for s in common])
    low, high = confidence_interval(x, y, "mean")
    return float(x.mean()), float(y.mean()), float((x - y).mean()), low, high, len(common)


def delta_row(delay, level, risk, neutral, metric, stat):
    """One row of HEADER. Relative columns: Δ and its CI in % of the neutral's statistic,
    for the rate in percentage points."""
    if metric == "lost":
        a, b, value, low, high, pairs = lost_rates(delay, level, risk, neutral)
        scale = 100.0
    else:
        d = paired_delta(delay.stats(level, risk, metric), delay.stats(level, neutral, metric),
                         stat)
        a, b, value, low, high, pairs = d.a, d.b, d.value, d.low, d.high, d.pairs
        scale = 100.0 / abs(d.b) if d.b and math.isfinite(d.b) else math.nan
    method = "paired t" if stat in ("mean", "rate") else "bootstrap"
    return [risk, neutral, level, metric, stat, a, b, value, low, high, pairs, method,
            value * scale, low * scale, high * scale]


def formulation_rows(delay, pairs):
    """Rows of HEADER (without the formulation) for each pair, level and panel."""
    return [delta_row(delay, level, risk, neutral, metric, stat)
            for risk, neutral in pairs for level in delay.levels()
            if (level, risk) in delay.groups and (level, neutral) in delay.groups
            for metric, stat, _ in PANELS]


def present(delay):
    """{formulation: its pairs that the delay study ran}, the formulations with any."""
    designs = set(delay.designs())
    out = {name: tuple(p for p in pairs if set(p) <= designs)
           for name, pairs in FORMULATIONS.items()}
    return {name: pairs for name, pairs in out.items() if pairs}


def verdict(row):
    """'pays' when the risk design is clearly lower (by at least 1 % of the neutral's
    statistic, or 1 point of rate, and the CI below 0), 'costs' when clearly higher."""
    rel, rel_low, rel_high = row[-3:]
    if not all(math.isfinite(v) for v in (rel, rel_low, rel_high)):
        return None
    if rel <= -100 * NOISE and rel_high < 0:
        return "pays"
    if rel >= 100 * NOISE and rel_low > 0:
        return "costs"
    return None


def effect_text(row):
    unit = " points" if row[4] == "rate" else " %"
    return f"{row[12]:+.1f}{unit}, CI {row[13]:+.1f} to {row[14]:+.1f}{unit}"


def hits_text(label, hits, kind):
    """'label at h_max a, b s (largest effect at b s, CI ...)' of the rows hits."""
    top = (min if kind == "pays" else max)(hits, key=lambda r: r[12])
    levels = ", ".join(fmt(r[2]) for r in hits)
    where = "" if len(hits) == 1 else f"largest at {fmt(top[2])} s: "
    return f"{label} at h_max {levels} s ({where}{effect_text(top)})"


def pair_sentence(rows, risk, neutral):
    """Where risk pays and where it costs against neutral: per panel, the levels and the
    largest effect with its CI."""
    parts = {"pays": [], "costs": []}
    for metric, stat, label in PANELS:
        mine = [r for r in rows if (r[0], r[1], r[3], r[4]) == (risk, neutral, metric, stat)]
        for kind in parts:
            hits = [r for r in mine if verdict(r) == kind]
            if hits:
                parts[kind].append(hits_text(label, hits, kind))
    pays = f"pays on {'; '.join(parts['pays'])}" if parts["pays"] else "pays nowhere"
    costs = f"costs on {'; '.join(parts['costs'])}" if parts["costs"] else "costs nowhere"
    return f"{risk} against {neutral} {pays}; it {costs}"


def paragraph(rows_by_formulation, levels, margins=None):
    """The regime map in words, computed from its rows; margins: the designs' (smallest,
    largest) delay margin in s, or None."""
    span = "" if margins is None else \
        f"; the designs' delay margins {fmt(margins[0])} to {fmt(margins[1])} s"
    text = [f"Where the risk constraint pays (delay study, h_max {fmt(levels[0])} to "
            f"{fmt(levels[-1])} s, paired by scenario{span}): 'pays' is a Δ(risk - neutral) "
            f"at least {100 * NOISE:g} % of the neutral's statistic (1 point of the "
            "lost-synchronism rate) below 0 with its 95 % CI below 0, 'costs' the same "
            "above; every other difference is within 1 % or its CI spans 0."]
    for name, rows in rows_by_formulation.items():
        pairs = dict.fromkeys((r[0], r[1]) for r in rows)
        text.append(f"With {name}: " + ". ".join(pair_sentence(rows, *p) for p in pairs) + ".")
    missing = [n for n in FORMULATIONS if n not in rows_by_formulation]
    if missing:
        designs = ", ".join(r for n in missing for r, _ in FORMULATIONS[n])
        text.append(f"Not in this run: {' and '.join(missing)} ({designs}); "
                    "the map has no panel for them.")
    return " ".join(text)


def margin_span(inputs, formulations):
    """(smallest, largest) delay margin in s of the map's designs (the design table), or
    None without the table."""
    designs = sorted({d for pairs in formulations.values() for p in pairs for d in p})
    try:
        margins = [m for m, _ in table_margins(inputs, designs).values()]
    except NotRun:
        return None
    return (min(margins), max(margins)) if margins else None


def draw_panels(axes, rows, pairs, margins):
    for ax, (metric, stat, label) in zip(axes, PANELS):
        if margins:
            ax.axvspan(*margins, color="grey", alpha=0.2, label="delay margins")
        for k, (risk, neutral) in enumerate(pairs):
            mine = [r for r in rows if (r[0], r[3], r[4]) == (risk, metric, stat)]
            x = np.array([r[2] for r in mine]) + 0.004 * (k - 0.5)  # side by side
            y = np.array([r[12] for r in mine])
            err = np.array([[r[12] - r[13] for r in mine], [r[14] - r[12] for r in mine]])
            ax.errorbar(x, y, yerr=np.nan_to_num(err), marker="o", capsize=3,
                        label=f"{risk} - {neutral}")
        ax.axhline(0.0, color="black", linewidth=0.8)
        ax.set_title(label, fontsize=9)
        ax.set_xlabel(LEVEL_AXIS["delay"], fontsize=8)
        ax.set_ylabel("Δ (points)" if stat == "rate" else "Δ (% of neutral)", fontsize=8)
        ax.grid(True, alpha=0.3)


def regime_map(inputs, figdir):
    caption = ("Regime map: paired Δ(risk - neutral) against h_max, relative to the neutral "
               "design's statistic (the lost-synchronism rate in points), with 95 % CIs "
               "(paired t for means and rates, bootstrap over scenarios otherwise); one row "
               "per risk formulation; grey: the designs' delay margins (design table).")
    delay = study(inputs, "delay")
    formulations = present(delay)
    if not formulations:
        raise NotRun("no risk design with its neutral twin in results/delay.csv")
    rows = {name: formulation_rows(delay, pairs) for name, pairs in formulations.items()}
    fig, axes = plt.subplots(len(rows), len(PANELS), figsize=(3.2 * len(PANELS),
                             3.2 * len(rows) + 0.6), squeeze=False)
    margins = margin_span(inputs, formulations)
    for line, (name, pairs) in zip(axes, formulations.items()):
        draw_panels(line, rows[name], pairs, margins)
        line[0].annotate(name, xy=(0, 1.15), xycoords="axes fraction", fontsize=10,
                         weight="bold")
        line[-1].legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0))  # its pairs
    fig.tight_layout()
    save_figure(fig, figdir, "regime-map", HEADER,
                [[name] + r for name, table in rows.items() for r in table])
    return Figure("regime-map", caption, note=paragraph(rows, delay.levels(), margins))
