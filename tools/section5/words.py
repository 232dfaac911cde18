"""Numbers in words, and the relative difference below which no claim rests on one."""
import math

import numpy as np

# Relative differences below NOISE are 'equal within 1 %': no claim of "smaller" or
# "larger" rests on them. SLIGHT bounds the paper's "slightly increased" mean.
NOISE = 0.01
EQUAL = "equal within 1 %"  # change()'s words for a difference below NOISE
SLIGHT = 0.05


def fmt(x):
    if isinstance(x, (bool, np.bool_)):
        return "yes" if x else "no"
    if isinstance(x, (int, np.integer)):
        return str(x)
    if math.isnan(x):
        return "nan"
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return f"{x:.4g}"


def relative(a, b):
    """(a - b) / |b|, with +-inf when only one of them is infinite or b is 0."""
    if a == b:
        return 0.0
    if math.isnan(a) or math.isnan(b):
        return math.nan
    if math.isinf(a) or math.isinf(b) or b == 0:
        return math.inf if a > b else -math.inf
    return (a - b) / abs(b)


def change(a, b):
    """a against b: '+2.0 %', '-35.1 %', 'equal within 1 %' or 'not comparable'."""
    r = relative(a, b)
    if math.isnan(r):
        return "not comparable"
    if abs(r) < NOISE:
        return EQUAL
    if math.isinf(r):
        return "+inf" if r > 0 else "-inf"
    return f"{100 * r:+.1f} %"


def lower(a, b):
    """a is below b by at least NOISE (relative)."""
    return relative(a, b) <= -NOISE


def higher(a, b):
    return relative(a, b) >= NOISE


def versus(name, a, b):
    return f"{name} {fmt(a)} vs {fmt(b)} ({change(a, b)})"


def verdict(ok):
    return "yes" if ok else "no"


def pct(x, sign=False):
    if not math.isfinite(x):
        return fmt(x)
    return f"{100 * x:+.3g} %" if sign else f"{100 * x:.3g} %"
