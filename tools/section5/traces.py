"""The swing peak and settling time of a bus-3 frequency trace (traces/<fig>.csv)."""
import math

import numpy as np

from .inputs import NotRun
from .words import fmt

# The exciter impulse moves bus 3's frequency at the first sample (t = 0.01 s) by the same
# amount whatever the design: the design shows from the swing that follows.
SWING_FROM_S = 0.1
SETTLING_BAND = 0.02  # of the largest swing peak of the compared curves
SWING_RULE = (f"swing peak: the largest |Δf| of bus 3 from {SWING_FROM_S} s on (after the "
              "exciter impulse's own first samples); settling time: the time after which "
              f"|Δf| stays within {100 * SETTLING_BAND:g} % of the largest swing peak of the "
              "compared curves; both on traces/fig4.csv, the one scenario of the set the run "
              "folder holds per-step traces of (results/ has whole-run peaks only), so they "
              "carry no CI; a trace that stops (lost synchronism) has both infinite")


def swing_peak(time_s, deviation, from_s=SWING_FROM_S):
    """The largest |deviation| from from_s on; inf when the trace stops (NaN samples: the
    run lost synchronism), nan when nothing is that late."""
    late = np.asarray(deviation, dtype=float)[np.asarray(time_s) >= from_s]
    if late.size == 0:
        return math.nan
    if np.isnan(late).any():
        return math.inf
    return float(np.max(np.abs(late)))


def settling_time(time_s, deviation, band):
    """The first sample time from which |deviation| stays within band to the trace's end;
    inf when the last sample is outside it or the trace stops (NaN)."""
    size = np.abs(np.asarray(deviation, dtype=float))
    if np.isnan(size).any() or size[-1] > band:
        return math.inf
    outside = np.nonzero(size > band)[0]
    return float(time_s[0] if outside.size == 0 else time_s[outside[-1] + 1])


def trace_column(meta, columns, design):
    """The column of a trace figure that holds `design`'s curve (its name, or a description
    naming it first)."""
    for column in columns:
        described = str(meta.get("curves", {}).get(column, ""))
        if column == design or described.split(" ")[0] == design:
            return column
    raise NotRun(f"no curve of {design} in its trace")


def swings(inputs, fig, designs):
    """({design: (swing peak, settling time)}, the band, the trace's set/scenario)."""
    if fig not in inputs.traces:
        raise NotRun(f"traces/{fig}.csv absent")
    table, meta = inputs.traces[fig]
    time = np.array([r["time_s"] for r in table.rows])
    curves = {d: np.array([r[trace_column(meta, table.columns, d)] for r in table.rows],
                          dtype=float) for d in designs}
    peaks = {d: swing_peak(time, y) for d, y in curves.items()}
    band = SETTLING_BAND * max((v for v in peaks.values() if math.isfinite(v)),
                               default=math.nan)
    out = {d: (peaks[d], settling_time(time, y, band)) for d, y in curves.items()}
    return out, band, f"{meta.get('set', '?')}/{meta.get('scenario', '?')}"


def swing_text(swing, band, where):
    return f"traces/fig4.csv ({where}, band {fmt(band)} Hz): " + ", ".join(
        f"{d} swing peak {fmt(p)} Hz, settles at {fmt(t)} s" for d, (p, t) in swing.items())
