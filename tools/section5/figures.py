"""Figs. 3-14: figures/figN.png and figures/figN.csv, the data of each as plotted."""
import io
import math
from dataclasses import dataclass

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .inputs import NotRun, study  # noqa: E402
from .output import csv_text, write_atomic  # noqa: E402
from .paper import (LEVEL_AXIS, LOSS_MODEL, METRIC_LABEL, TRACE_DIFFERENCES,  # noqa: E402
                    TRACE_FIGURES)
from .words import fmt  # noqa: E402

# An exciter impulse moves bus 3's frequency at the first sample (t = 0.01 s) by the same
# amount whatever the design: the trace figures' y-range is set from here on.
SWING_FROM_S = 0.1


def save_figure(fig, figdir, name, header, rows):
    """figures/<name>.png and figures/<name>.csv (the plotted data)."""
    png = io.BytesIO()
    fig.savefig(png, format="png", dpi=100)
    plt.close(fig)
    write_atomic(figdir / f"{name}.png", png.getvalue())
    write_atomic(figdir / f"{name}.csv", csv_text(header, rows))


def log_scale_if_wide(ax, values, axis="y"):
    """Log scale when positive values span more than two decades (e.g. no-WADC's cost)."""
    finite = np.asarray([v for v in values if math.isfinite(v)])
    if finite.size and finite.min() > 0 and finite.max() / finite.min() > 100:
        (ax.set_yscale if axis == "y" else ax.set_xscale)("log")


@dataclass
class Figure:
    name: str
    caption: str
    note: str = ""      # markdown under the image (computed numbers)
    not_run: str = ""   # why the figure was not drawn


def chart_top(inputs):
    """The top of Fig. 3: thrice the no-WADC cost or the highest start of a curve. Higher
    evaluations are L-BFGS line-search trials of unstable gains (R0 up to inf); drawn to
    scale they would flatten the descent, so they run off the chart (and are counted)."""
    tops = [t.rows[0]["R0"] for t in inputs.curves.values()] + [inputs.baseline or 0.0]
    return 3 * max(v for v in tops if math.isfinite(v))


def convergence_panel(ax, evaluation, r0, top, color, design):
    """|R0 - R0 final| of one curve on a log axis: a line where R0 is above its final value,
    dots where below (a risk design's lambda = 0 solve passes under the R0 it ends at). The
    final evaluation itself (0) and the trials above the chart's top are left out. Returns
    the gaps drawn."""
    gap = r0 - r0[-1]
    drawn = np.isfinite(gap) & (gap != 0) & (r0 <= top)
    above = np.where(drawn & (gap > 0), gap, np.nan)
    ax.plot(evaluation, above, "-", color=color, linewidth=1, label=f"{design}: above final")
    below = drawn & (gap < 0)
    if below.any():
        ax.plot(np.asarray(evaluation)[below], -gap[below], ".", color=color, markersize=2,
                alpha=0.5, label=f"{design}: below final")
    return np.abs(gap[drawn])


def fig3(inputs, figdir):
    caption = "LQR trajectories during training: (a) the cost (log scale), the no-WADC cost " \
              "as baseline; (b) convergence, |R0 - R0 final| (log scale), evaluations below " \
              "the final R0 as dots."
    if not inputs.curves:
        raise NotRun("no curves/<design>.curve.csv")
    top = chart_top(inputs)
    fig, (ax, ax_gap) = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    rows, note, bottom = [], ["| design | evaluations | above the chart | pool refreshes | "
                              "final λ | first R0 | final R0 | final R0 / no-WADC |",
                              "|---|---|---|---|---|---|---|---|"], math.inf
    gaps = []
    for design, table in inputs.curves.items():
        evaluation = [r["evaluation"] for r in table.rows]
        series = {k: np.array([r[k] for r in table.rows]) for k in ("R0", "L")}
        # The Lagrangian is what a risk design descends; drawn only where it is not R0.
        drawn = ["R0"] + (["L"] if np.any(series["L"] != series["R0"]) else [])
        color = None
        for k in drawn:
            # Off-chart values drawn just above the top (matplotlib's log scale overflows
            # on 1e304), nan as a gap.
            y = np.minimum(series[k], 10 * top)
            line, = ax.plot(evaluation, y, "-" if k == "R0" else "--", color=color,
                            linewidth=1 if k == "R0" else 0.8,
                            label=f"{design}: {'R0' if k == 'R0' else 'L(K, λ)'}")
            color = line.get_color()
            rows += [(design, k, e, v) for e, v in zip(evaluation, series[k])]
            positive = series[k][series[k] > 0]
            bottom = min(bottom, positive.min() if positive.size else math.inf)
        gaps.append(convergence_panel(ax_gap, evaluation, series["R0"], top, color, design))
        last = table.rows[-1]
        ratio = last["R0"] / inputs.baseline if inputs.baseline else math.nan
        note.append(f"| {design} | {len(table.rows)} | {int(np.sum(~(series['R0'] <= top)))} | "
                    f"{last['refresh']} | {fmt(last['lambda'])} | {fmt(table.rows[0]['R0'])} | "
                    f"{fmt(last['R0'])} | {fmt(ratio)} |")
    if inputs.baseline is not None:
        ax.axhline(inputs.baseline, color="k", linestyle=":", label="no-WADC")
        rows.append(("no-WADC", "R0", "", inputs.baseline))
        note.append(f"\nno-WADC cost (curves/no-wadc.json): {fmt(inputs.baseline)}. Above "
                    f"the chart: evaluations with R0 above {fmt(top)} (or nan), line-search "
                    "trials; they are in the figure's CSV.")
    ax.set_yscale("log")
    ax.set_ylim(bottom / 2 if math.isfinite(bottom) else top / 1e3, top)
    ax.set_ylabel("cost")
    ax.set_title("(a) cost", fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1), borderaxespad=0)
    ax_gap.set_yscale("log")
    gaps = np.concatenate(gaps)
    if gaps.size:
        ax_gap.set_ylim(gaps.min() / 2, gaps.max() * 2)
    ax_gap.set_xlabel("objective evaluation")
    ax_gap.set_ylabel("|R0 - R0 final|")
    ax_gap.set_title("(b) convergence of R0", fontsize=9)
    ax_gap.grid(True, which="both", alpha=0.3)
    ax_gap.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1), borderaxespad=0)
    fig.tight_layout()
    save_figure(fig, figdir, "fig3", ["design", "series", "evaluation", "value"], rows)
    return Figure("fig3", caption, "\n".join(note))


LIMIT_MARGIN = 0.08  # of the plotted range, above and below the data


def trace_limits(time_s, series, from_s=SWING_FROM_S):
    """(bottom, top) of a trace panel: the finite samples from from_s on, with a margin. The
    impulse's own first samples (identical for every design) would otherwise set the range
    and flatten the swings that tell the designs apart."""
    late = np.asarray(time_s) >= from_s
    values = np.concatenate([np.asarray(y, dtype=float)[late] for y in series]) \
        if series else np.array([])
    values = values[np.isfinite(values)]
    if values.size == 0:
        return -1.0, 1.0
    low, high = float(values.min()), float(values.max())
    pad = LIMIT_MARGIN * (high - low) or LIMIT_MARGIN * max(abs(high), 1e-12)
    return low - pad, high + pad


def trace_panel(ax, time_s, curves, first_color=0):
    """Plot {label: y} on ax (colours from the cycle's first_color on) with the y-range of
    trace_limits; a sample before SWING_FROM_S beyond it is said in the panel. Returns the
    limits set."""
    for n, (label, y) in enumerate(curves.items()):
        ax.plot(time_s, y, label=label, linewidth=1, color=f"C{(first_color + n) % 10}")
    bottom, top = trace_limits(time_s, list(curves.values()))
    ax.set_ylim(bottom, top)
    early = np.asarray(time_s) < SWING_FROM_S
    off = [float(v) for y in curves.values() for v in np.asarray(y, dtype=float)[early]
           if np.isfinite(v) and not bottom <= v <= top]
    if off:
        ax.text(0.99, 0.03, f"before {SWING_FROM_S:g} s off scale (the impulse): up to "
                f"{fmt(max(off, key=abs))}", transform=ax.transAxes, ha="right", fontsize=7)
    ax.grid(True, alpha=0.3)
    return bottom, top


def trace_differences(name, columns, data):
    """{"A - B": y_A - y_B} of the figure's TRACE_DIFFERENCES whose columns it has."""
    by_name = {c.lower(): c for c in columns}
    out = {}
    for a, b in TRACE_DIFFERENCES.get(name, ()):
        if a.lower() in by_name and b.lower() in by_name:
            out[f"{a} - {b}"] = data[by_name[a.lower()]] - data[by_name[b.lower()]]
    return out


def trace_figure(name):
    def draw(inputs, figdir):
        if name not in inputs.traces:
            raise NotRun(f"traces/{name}.csv or traces/{name}.json absent")
        table, meta = inputs.traces[name]
        labels = meta.get("curves", {})
        time = np.array([r["time_s"] for r in table.rows])
        data = {c: np.array([r[c] for r in table.rows]) for c in table.columns[1:]}
        differences = trace_differences(name, table.columns[1:], data)
        fig, axes = plt.subplots(2 if differences else 1, 1, sharex=True, squeeze=False,
                                 figsize=(9, 5.6 if differences else 3.8),
                                 height_ratios=[2, 1] if differences else [1])
        trace_panel(axes[0, 0], time, {labels.get(c, c): y for c, y in data.items()})
        late = time >= SWING_FROM_S
        note = [f"Set {meta.get('set', '?')}, scenario {meta.get('scenario', '?')}.", "",
                f"| curve | peak abs deviation from {SWING_FROM_S:g} s on (Hz) | at (s) | "
                "mean square over the trace (Hz²) |", "|---|---|---|---|"]
        for column, y in data.items():
            finite = late & np.isfinite(y)
            peak = int(np.argmax(np.where(finite, np.abs(y), -1))) if finite.any() else None
            note.append(f"| {labels.get(column, column)} | "
                        f"{fmt(abs(y[peak])) if peak is not None else 'nan'} | "
                        f"{fmt(time[peak]) if peak is not None else 'nan'} | "
                        f"{fmt(float(np.nanmean(y ** 2)))} |")
        axes[0, 0].set_title(f"{meta.get('title', name)}\nset {meta.get('set', '?')}, "
                             f"scenario {meta.get('scenario', '?')}", fontsize=10)
        axes[0, 0].set_ylabel(meta.get("signal", "frequency deviation (Hz)"), fontsize=8)
        axes[0, 0].legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1),
                          borderaxespad=0)
        if differences:
            # Colours apart from the curves', so a difference is not read as a design.
            trace_panel(axes[1, 0], time, differences, first_color=len(data))
            axes[1, 0].axhline(0, color="k", linewidth=0.5)
            axes[1, 0].set_ylabel("difference (Hz)", fontsize=8)
            axes[1, 0].legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1),
                              borderaxespad=0)
            note.append(f"\nLower panel: the difference of the curves ({', '.join(differences)})"
                        " on the same time axis.")
        axes[-1, 0].set_xlabel("time (s)")
        fig.tight_layout()
        header = list(table.columns) + list(differences)
        rows = [[r[c] for c in table.columns] + [d[k] for d in differences.values()]
                for k, r in enumerate(table.rows)]
        save_figure(fig, figdir, name, header, rows)
        return Figure(name, TRACE_FIGURES[name], "\n".join(note))
    return draw


BOX_HEADER = ["panel", "level", "design", "runs", "completed", "lost_synchronism", "min",
              "q1", "median", "q3", "max", "mean"]


def box_panel(ax, panel, groups):
    """Box plots of groups [(label, level, design, Stats)] on ax: box over the completed
    runs, whiskers at min and max (the paper's), the mean as a marker, lost counts in the
    labels. Returns the rows of the figure's CSV."""
    stats, positions, rows = [], [], []
    for i, (label, level, design, s) in enumerate(groups, start=1):
        rows.append([panel, level, design, s.runs, s.completed, s.lost, s.min, s.q1,
                     s.median, s.q3, s.max, s.mean])
        if s.completed:
            stats.append({"label": label, "whislo": s.min, "q1": s.q1, "med": s.median,
                          "q3": s.q3, "whishi": s.max, "mean": s.mean, "fliers": []})
            positions.append(i)
    if stats:
        ax.bxp(stats, positions=positions, showmeans=True, showfliers=False, widths=0.6)
    ax.set_xticks(range(1, len(groups) + 1))
    ax.set_xticklabels([f"{label}\nlost {s.lost}/{s.runs}" for label, _, _, s in groups],
                       fontsize=7)
    log_scale_if_wide(ax, [v for st in stats for v in (st["whislo"], st["whishi"])])
    ax.grid(True, axis="y", which="both", alpha=0.3)
    return rows


def fig8(inputs, figdir):
    caption = "LQR objective over the test scenarios at each maximum delay (box: quartiles " \
              "and median of the completed runs, whiskers: min and max, triangle: mean)."
    delay = study(inputs, "delay")
    levels = delay.levels()
    fig, axes = plt.subplots(len(levels), 1, figsize=(8, 3.2 * len(levels)), squeeze=False)
    rows = []
    for ax, level in zip(axes[:, 0], levels):
        groups = [(d, level, d, delay.stats(level, d, "objective"))
                  for d in delay.designs(level)]
        rows += box_panel(ax, "objective", groups)
        ax.set_title(f"h_max = {fmt(level)} s", fontsize=10)
        ax.set_ylabel("objective")
    fig.tight_layout()
    save_figure(fig, figdir, "fig8", BOX_HEADER, rows)
    return Figure("fig8", caption)


def fig10(inputs, figdir):
    caption = "(a) Objective and (b) state cost for different risk tolerances c."
    tolerance = study(inputs, "tolerance")
    fig, axes = plt.subplots(2, 1, figsize=(7, 7))
    rows = []
    for ax, metric in zip(axes, ("objective", "state_cost")):
        groups = [(f"c = {fmt(lv)} Rc(VSC)\n{d}", lv, d, tolerance.stats(lv, d, metric))
                  for lv in tolerance.levels() for d in tolerance.designs(lv)]
        rows += box_panel(ax, metric, groups)
        ax.set_ylabel(METRIC_LABEL[metric])
    fig.tight_layout()
    save_figure(fig, figdir, "fig10", BOX_HEADER, rows)
    return Figure("fig10", caption)


BAND_HEADER = ["study", "design", "level", "runs", "completed", "lost_synchronism", "mean",
               "min", "max"]


def band_lines(inputs, series, metric):
    """[(study, design, label, style, [(level, Stats)])] of the series (study, design,
    label, style) that have runs; NotRun when none has."""
    lines = []
    for study_name, design, label, style in series:
        st = inputs.studies.get(study_name)
        points = [(lv, st.stats(lv, design, metric)) for lv in st.levels()] if st else []
        points = [(lv, s) for lv, s in points if s is not None]
        if points:
            lines.append((study_name, design, label, style, points))
    if not lines:
        files = dict.fromkeys(f"results/{s[0]}.csv" for s in series)
        designs = dict.fromkeys(s[1] for s in series)
        raise NotRun(f"no run of {', '.join(designs)} in {' or '.join(files)}")
    return lines


BAND_MARKERS = ("o", "s", "^", "D")


def band_figure(name, caption, series, metric, xlabel):
    """Mean line and min-max band over the levels of each series."""
    def draw(inputs, figdir):
        lines = band_lines(inputs, series, metric)
        fig, ax = plt.subplots(figsize=(8, 5))
        rows, values = [], []
        for n, (study_name, design, label, style, points) in enumerate(lines):
            x = [lv for lv, _ in points]
            mean, lo, hi = ([getattr(s, k) for _, s in points] for k in ("mean", "min", "max"))
            lost = sum(s.lost for _, s in points)
            runs = sum(s.runs for _, s in points)
            # Bands under every line (zorder), faint, their edges dotted: where two overlap
            # both edges and both means stay readable. The caption says what a band is.
            color = f"C{n % 10}"
            ax.fill_between(x, lo, hi, color=color, alpha=0.1, linewidth=0, zorder=1)
            for edge in (lo, hi):
                ax.plot(x, edge, ":", color=color, linewidth=1, zorder=2)
            # Each later series a smaller marker of its own: equal means stay visible.
            ax.plot(x, mean, style, marker=BAND_MARKERS[n % len(BAND_MARKERS)],
                    markersize=max(9 - 2 * n, 3), color=color, zorder=3 + n,
                    label=f"{label} (lost {lost}/{runs})")
            rows += [[study_name, design, lv, s.runs, s.completed, s.lost, s.mean, s.min, s.max]
                     for lv, s in points]
            values += lo + hi
        log_scale_if_wide(ax, values)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(METRIC_LABEL[metric])
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2,
                  title="line: mean; band (dotted edges): min to max", title_fontsize=7)
        fig.tight_layout()
        save_figure(fig, figdir, name, BAND_HEADER, rows)
        return Figure(name, caption)
    return draw


FIGURES = [
    ("fig3", fig3),
    ("fig4", trace_figure("fig4")),
    ("fig5", trace_figure("fig5")),
    ("fig6", trace_figure("fig6")),
    ("fig7", trace_figure("fig7")),
    ("fig8", fig8),
    ("fig9", band_figure(
        "fig9", "State costs of VSC and VSC-Risk under varying maximum delays (line: mean, "
        "band: min to max over the completed runs).",
        [("delay", "VSC", "VSC", "-"), ("delay", "VSC-Risk", "VSC-Risk", "-")],
        "state_cost", LEVEL_AXIS["delay"])),
    ("fig10", fig10),
    ("fig11", trace_figure("fig11")),
    ("fig12", band_figure(
        "fig12", "MSFD of VSC-OP and VSC-Risk-OP over RES perturbation levels (line: mean, "
        "band: min to max).",
        [("operating_point", "VSC-OP", "VSC-OP", "-"),
         ("operating_point", "VSC-Risk-OP", "VSC-Risk-OP", "-")],
        "msfd_coi_hz2", LEVEL_AXIS["operating_point"])),
    ("fig13", trace_figure("fig13")),
    ("fig14", band_figure(
        "fig14", "MSFD of VSC-PL and VSC-Risk-PL under varying packet-loss probability "
        "(line: mean, band: min to max); each line names its loss model.",
        [(s, d, f"{d}, {LOSS_MODEL[s]}", "-" if s == "packet_loss" else "--")
         for s in ("packet_loss", "packet_loss_slot") for d in ("VSC-PL", "VSC-Risk-PL")],
        "msfd_coi_hz2", LEVEL_AXIS["packet_loss"])),
]


def make_figures(inputs, figdir):
    """Every figure, or its not-run reason; a not-run figure's old files are removed so
    that the folder holds only this run's figures."""
    out = []
    for name, draw in FIGURES:
        try:
            out.append(draw(inputs, figdir))
        except NotRun as why:
            for ext in ("png", "csv"):
                (figdir / f"{name}.{ext}").unlink(missing_ok=True)
            out.append(Figure(name, "", not_run=str(why)))
    return out


def regime_map(inputs, figdir):
    from .regime import regime_map as draw  # here: regime.py imports this module
    return draw(inputs, figdir)


FIGURES.append(("regime-map", regime_map))
