"""Paired differences: the sets of a run share their draws (core/experiments/test_sets.hpp),
so two designs, or two levels, compare scenario by scenario (paired t for a mean, a
percentile bootstrap for another statistic)."""
import math
from dataclasses import dataclass

import numpy as np
from scipy.stats import t as student_t

from .words import EQUAL, NOISE, change, fmt, lower, relative

BOOTSTRAP_RESAMPLES = 2000
BOOTSTRAP_SEED = 20  # fixed: the same run gives the same intervals
STATISTIC = {"mean": np.mean, "std": np.std, "worst": np.max, "max": np.max, "min": np.min,
             "range": np.ptp}  # "max": of the completed runs only, "worst": inf if one lost
INFINITE_WHEN_LOST = ("worst", "range")  # as Stats has them
PAIRING_RULE = (
    "Every comparison of two designs or two levels is paired by scenario (scenario n of "
    "every set is the same draw: sets/<set>/index.csv): Δ = a - b over the scenarios both "
    "completed, with a 95 % CI; for a mean, the mean signed paired difference and a paired "
    "t interval; for a std, max or range, the difference of the statistic and a percentile "
    f"bootstrap over scenarios ({BOOTSTRAP_RESAMPLES} resamples, seed {BOOTSTRAP_SEED}).")


def paired_values(a, b):
    """The completed values of Stats a and b on the scenarios both completed, in a's order."""
    of_b = dict(zip(b.scenarios, b.values))
    common = [k for k, s in enumerate(a.scenarios) if s in of_b]
    return a.values[common], np.array([of_b[a.scenarios[k]] for k in common], dtype=float)


@dataclass
class Delta:
    """`stat` of a against b on their common completed scenarios."""
    stat: str
    a: float      # the statistic of a (inf for worst and range when a lost synchronism)
    b: float
    value: float  # stat(a) - stat(b) over the pairs
    low: float    # the 95 % interval of value
    high: float
    pairs: int

    def words(self):
        """The relative change with its CI relative to b: 'equal within 1 %' says whether
        the whole CI is inside +-1 % too."""
        r = relative(self.a, self.b)
        if not (math.isfinite(r) and math.isfinite(self.low) and self.b != 0):
            return change(self.a, self.b)
        low, high = (100 * x / abs(self.b) for x in (self.low, self.high))
        interval = f"CI {low:+.2g} % to {high:+.2g} %"
        if abs(r) >= NOISE:
            return f"{100 * r:+.1f} %, {interval}"
        inside = max(-low, high) < 100 * NOISE
        return f"{EQUAL}, {interval}" + ("" if inside else ": not all inside")

    def text(self):
        method = "paired t" if self.stat == "mean" else "bootstrap"
        return f"Δ {self.value:+.3g}, 95 % CI [{self.low:+.3g}, {self.high:+.3g}] " \
               f"({method}, {self.pairs} pairs)"


def confidence_interval(x, y, stat):
    """95 % interval of stat(x) - stat(y) over paired samples (nan below two pairs)."""
    n = x.size
    if n < 2:
        return math.nan, math.nan
    if stat == "mean":
        d = x - y
        half = student_t.ppf(0.975, n - 1) * float(np.std(d, ddof=1)) / math.sqrt(n)
        return float(d.mean()) - half, float(d.mean()) + half
    f = STATISTIC[stat]
    pick = np.random.default_rng(BOOTSTRAP_SEED).integers(0, n, size=(BOOTSTRAP_RESAMPLES, n))
    boot = f(x[pick], axis=1) - f(y[pick], axis=1)
    low, high = np.percentile(boot, [2.5, 97.5])
    return float(low), float(high)


def paired_delta(a, b, stat):
    x, y = paired_values(a, b)
    f = STATISTIC[stat]
    sa, sb = (float(f(v)) if v.size else math.nan for v in (x, y))
    low, high = confidence_interval(x, y, stat)
    delta = Delta(stat, sa, sb, sa - sb, low, high, int(x.size))
    if stat in INFINITE_WHEN_LOST:
        delta.a = math.inf if a.lost else sa
        delta.b = math.inf if b.lost else sb
    return delta


# Appended to the rule of each claim that compares designs' statistics over a set.
LOST_RULE = " A run that lost synchronism is worse than any completed one: of two " \
    "designs, the one with fewer such runs is the better whatever the statistic."


def clearly_below(d):
    """Delta d says a < b: by at least NOISE (relative), and its 95 % CI below 0."""
    return lower(d.a, d.b) and d.high < 0


def below(a, b, stat):
    """Stats a's `stat` clearly below b's: the lost-synchronism counts decide when they
    differ, else the statistic over the scenarios both completed, by at least NOISE and
    with the paired 95 % CI of a - b below 0."""
    if a.lost != b.lost:
        return a.lost < b.lost
    return clearly_below(paired_delta(a, b, stat))


def below_completed(a, b, stat):
    """As below, on the scenarios both completed whatever the lost-synchronism counts."""
    return clearly_below(paired_delta(a, b, stat))


def within(d, tolerance):
    """Delta d's whole 95 % CI inside +-tolerance of b's statistic: equal within it."""
    bound = tolerance * abs(d.b)
    return math.isfinite(d.low) and -bound <= d.low and d.high <= bound


DECIDES = "which decides"   # contrast()'s words when lost-synchronism counts decide


def contrast(a, b, stat):
    """a's `stat` against b's in words, paired, naming the lost counts when they decide."""
    d = paired_delta(a, b, stat)
    if a.lost != b.lost:
        return f"{fmt(d.a)} vs {fmt(d.b)} (lost synchronism {a.lost}/{a.runs} vs " \
               f"{b.lost}/{b.runs}, which decides), {d.text()}"
    return f"{fmt(d.a)} vs {fmt(d.b)} ({d.words()}; {d.text()})"


def steps(series, stat):
    """The paired change of `stat` between consecutive Stats of series, in words."""
    def step(a, b):
        d = paired_delta(b, a, stat)
        lost = f"lost {a.lost} -> {b.lost}" if a.lost != b.lost else d.words()
        return f"{lost} ({d.text()})"
    return ", ".join(step(a, b) for a, b in zip(series, series[1:]))


def rises(series, stat):
    return all(below(a, b, stat) for a, b in zip(series, series[1:]))


def falls(series, stat):
    return all(below(b, a, stat) for a, b in zip(series, series[1:]))


def lost_text(stats):
    """Lost-synchronism counts of {label: Stats}, for the evidence."""
    lost = [f"{k} {s.lost}/{s.runs}" for k, s in stats.items() if s.lost]
    return "lost synchronism: " + (", ".join(lost) if lost else "none")


def headline(label, d):
    """A paired Delta for the summary table: the difference, its CI, the relative change."""
    if math.isinf(d.a) or math.isinf(d.b):
        return f"{label}: {fmt(d.a)} vs {fmt(d.b)} (lost synchronism)"
    return f"{label}: Δ {d.value:+.3g}, CI [{d.low:+.3g}, {d.high:+.3g}] ({d.words()})"


def decisive(cases):
    """The summary of a claim's [(text, ok)] cases: the first that fails, else the first."""
    failing = [text for text, ok in cases if not ok]
    return (failing or [text for text, _ in cases] or ["-"])[0]


def step_cases(label, series, stat, rising=True):
    """[(text, ok)] of each step of series: its paired change and whether it goes the way
    `rising` says, clearly (below)."""
    out = []
    for a, b in zip(series, series[1:]):
        ok = below(a, b, stat) if rising else below(b, a, stat)
        out.append((headline(label, paired_delta(b, a, stat)), ok))
    return out
