#!/usr/bin/python3
"""Delay margin of a WADC gain: the largest fixed, equal WAMS link delay it keeps stable.

The project's channel model (core/control/wams_channel.hpp): control node l computes
u_l = -K_l x~(l), where x~(l) holds its own SG's state undelayed and every other SG's state
h steps old (a VSC node has no SG of its own: all its states are h steps old). With every
link's delay fixed at h steps the closed loop is the delay difference equation

    x_{t+1} = A1 x_t + A2 x_{t-h},   A1 = A - B K_own,   A2 = -B K_remote,

K_own the entries of K on each SG row's own generator, K_remote the rest
(tests/design_table_checks.py checks it against `wadc simulate` of the linear plant).

Margins are searched by bisection over h in [0, --max-delay] in whole steps (0.01 s),
assuming one stable-to-unstable crossing:

* linear: on the design model (`wadc linearize`: A, B discrete, dt = 0.01 s). Exact: the
  characteristic polynomial p(z) = det(z^{h+1} I - z^h A1 - A2) has n (h + 1) roots
  (n = 64), and p(z) = z^{n h} g(z) with g(z) = det(z I - A1 - z^{-h} A2). By the
  argument principle the number of roots on or outside the unit circle is n - W, W the
  winding number of g around 0 along |z| = 1, counted from the phase of g on an adaptively
  refined grid of the upper half circle (g(conj z) = conj g(z)). No lifted 64 (h + 1)
  state matrix is formed (the check compares with its dense eigenvalues up to h = 24).
* plant: on the 6th-order plant, by `wadc simulate` of a generated scenario (the gain, every
  link's delay fixed at h, one random speed impulse of 0.1 rad/s std on every generator at
  1 s, 30 s). Two tests of the same runs:
  - "envelope": the run keeps synchronism (exit 0) and the largest generator-bus
    frequency deviation over the last 5 s is below that over the first 5 s after the
    impulse;
  - "decay": "envelope" and the last 5 s's deviation also below the 5 s before them (the
    oscillation still shrinks at the end). The first 5 s hold the impulse's own kick, so
    a slowly growing oscillation passes "envelope" for a few steps of delay past the
    onset of growth; "decay" does not.

Usage: tools/delay_margin.py WADC GAIN [--case CASE] [--models linear,plant]
                             [--max-delay 1.0] [--work DIR] [--json]
Importable: linear_delay_margin(a, b, k, ...), plant_delay_margins(wadc, case, gain, ...).
"""
import argparse
import json
import math
import pathlib
import subprocess
import sys
import tempfile

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
CASE = ROOT / "scenarios/cases/ieee68.yaml"
STEP_S = 0.01
STATES_PER_GENERATOR = 4
PLANT_CRITERIA = ("envelope", "decay")


# ---------------------------------------------------------------------------------------
# The search
# ---------------------------------------------------------------------------------------

def bisect_margin(probe, max_steps, key="stable"):
    """Largest h in [0, max_steps] whose record probe(h) has record[key] true, by bisection.

    Returns (h, status): status "ok" (stable at h, unstable at h + 1), "beyond" (stable at
    max_steps: the margin exceeds the range) or "unstable" (unstable without delay, h None).
    Assumes one crossing from stable to unstable.
    """
    def stable(h):
        return probe(h)[key]

    if not stable(0):
        return None, "unstable"
    if stable(max_steps):
        return max_steps, "beyond"
    lo, hi = 0, max_steps
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if stable(mid):
            lo = mid
        else:
            hi = mid
    return lo, "ok"


def memoized(probe, progress=None):
    """probe with its records kept (one call per h) and each new record passed to progress.
    The returned function has the records by h in .records."""
    records = {}

    def cached(h):
        if h not in records:
            records[h] = probe(h)
            if progress:
                progress(records[h])
        return records[h]

    cached.records = records
    return cached


def describe_margin(h, status, max_steps):
    """The margin as the table prints it: "0.23 s", "> 1.00 s" or "unstable at 0"."""
    if status == "unstable":
        return "unstable at 0"
    if status == "beyond":
        return f"> {max_steps * STEP_S:.2f} s"
    return f"{h * STEP_S:.2f} s"


def margin_record(h, status, max_steps):
    """The JSON record of one margin."""
    return {"h_max_steps": h, "h_max_s": None if h is None else round(h * STEP_S, 10),
            "status": status, "text": describe_margin(h, status, max_steps)}


# ---------------------------------------------------------------------------------------
# The linear model
# ---------------------------------------------------------------------------------------

def load_linear_model(wadc, case, work_dir):
    """Discrete A, B of the design model, from `wadc linearize CASE --out work_dir`."""
    work_dir = pathlib.Path(work_dir)
    subprocess.run([str(wadc), "linearize", str(case), "--out", str(work_dir)], check=True,
                   capture_output=True, text=True)
    return (np.loadtxt(work_dir / "A.csv", delimiter=","),
            np.loadtxt(work_dir / "B.csv", delimiter=","))


def split_gain(k):
    """(K_own, K_remote): K's entries on each SG row's own generator, and the rest.

    Rows 0 .. n_g - 1 are the SGs' exciters in the case's order (row l's own SG is SG l);
    rows after them are VSCs, which own no SG.
    """
    num_generators = k.shape[1] // STATES_PER_GENERATOR
    own = np.zeros_like(k)
    for l in range(min(k.shape[0], num_generators)):
        cols = slice(STATES_PER_GENERATOR * l, STATES_PER_GENERATOR * (l + 1))
        own[l, cols] = k[l, cols]
    return own, k - own


def delay_system(a, b, k):
    """(A1, A2) of x_{t+1} = A1 x_t + A2 x_{t-h} for gain k (its rows: B's first columns)."""
    own, remote = split_gain(k)
    b_k = b[:, :k.shape[0]]
    return a - b_k @ own, -b_k @ remote


def _phase_of_g(a1, a2, h, theta, chunk=512):
    """arg g(e^{i theta}), g(z) = det(z I - A1 - z^{-h} A2), for an array of angles."""
    eye = np.eye(a1.shape[0])
    phases = np.empty(theta.size)
    for s in range(0, theta.size, chunk):
        z = np.exp(1j * theta[s:s + chunk])[:, None, None]
        sign, _ = np.linalg.slogdet(z * eye - a1 - z ** (-h) * a2)
        phases[s:s + chunk] = np.angle(sign)
    return phases


def _wrapped(d):
    """Phase differences wrapped to [-pi, pi)."""
    return (d + np.pi) % (2 * np.pi) - np.pi


def winding_number(a1, a2, h, initial_points=4096, max_jump=np.pi / 4, min_spacing=1e-10):
    """Winding number of g(z) = det(z I - A1 - z^{-h} A2) around 0 along |z| = 1.

    The upper half circle is sampled (initial_points + 32 h angles) and refined where the
    phase jumps by more than max_jump between neighbours, until no jump is left; the lower
    half mirrors it. Raises ArithmeticError for a root on the circle (refinement below
    min_spacing) or a non-integer count.
    """
    theta = np.linspace(0.0, np.pi, initial_points + 32 * h)
    phase = _phase_of_g(a1, a2, h, theta)
    while True:
        jumps = np.abs(_wrapped(np.diff(phase))) > max_jump
        if not jumps.any():
            break
        left = np.nonzero(jumps)[0]
        if np.min(theta[left + 1] - theta[left]) < min_spacing:
            raise ArithmeticError(f"h = {h}: a characteristic root on the unit circle")
        mid = 0.5 * (theta[left] + theta[left + 1])
        theta = np.insert(theta, left + 1, mid)
        phase = np.insert(phase, left + 1, _phase_of_g(a1, a2, h, mid))
    half_turns = np.sum(_wrapped(np.diff(phase))) / np.pi
    winding = round(half_turns)
    if abs(half_turns - winding) > 0.05:
        raise ArithmeticError(f"h = {h}: winding number {half_turns} is not an integer")
    return winding


def unstable_root_count(a1, a2, h):
    """Characteristic roots of x_{t+1} = A1 x_t + A2 x_{t-h} on or outside the unit circle.

    Without delay (h = 0) the eigenvalues of A1 + A2 themselves (the open loop has a root at
    z = 1 exactly, the common rotor angle, where the phase of g is undefined).
    """
    if h == 0:
        return int(np.sum(np.abs(np.linalg.eigvals(a1 + a2)) >= 1.0))
    return a1.shape[0] - winding_number(a1, a2, h)


def linear_probe(a1, a2, h):
    """The linear model's record at delay h: its unstable roots and whether there are none."""
    roots = unstable_root_count(a1, a2, h)
    return {"h": h, "stable": roots == 0, "unstable_roots": roots}


def linear_delay_margin(a, b, k, max_steps=100, progress=None):
    """The linear model's margin: (h_max in steps, status, probe records)."""
    a1, a2 = delay_system(a, b, k)
    probe = memoized(lambda h: linear_probe(a1, a2, h), progress)
    h, status = bisect_margin(probe, max_steps)
    return h, status, sorted(probe.records.values(), key=lambda r: r["h"])


# ---------------------------------------------------------------------------------------
# The 6th-order plant
# ---------------------------------------------------------------------------------------

PLANT_HORIZON_S = 30.0
IMPULSE_START_S = 1.0
IMPULSE_AMPLITUDE = 0.1   # rad/s, standard deviation of each SG's speed kick
WINDOW_S = 5.0


def plant_scenario(case, gain, h, num_generators, seed=1):
    """YAML text of the `wadc simulate` scenario for delay h (steps) on every link."""
    delays = ", ".join([f"{h * STEP_S:.2f}"] * num_generators)
    return "\n".join([
        f"# delay margin probe: every WAMS link {h * STEP_S:.2f} s late (tools/delay_margin.py)",
        f"case: {pathlib.Path(case).resolve()}",
        "plant: {model: 6th, exciters: paper}",
        f"horizon_s: {PLANT_HORIZON_S:g}",
        f"step_s: {STEP_S:g}",
        f"seed: {seed}",
        f"gain: {pathlib.Path(gain).resolve()}",
        f"channel: {{delays_s: [{delays}]}}",
        "disturbances:",
        f"  - {{type: impulse, channel: speed, generators: all, amplitude: {IMPULSE_AMPLITUDE:g},"
        f" random: true, start_s: {IMPULSE_START_S:g}}}",
        "",
    ])


def frequency_envelopes(trajectory_csv):
    """(first, previous, last): the largest |f - f(0)| over the generator buses in the first
    5 s after the impulse, in the 5 s before the last 5 s and in the last 5 s, Hz."""
    with open(trajectory_csv) as f:
        header = f.readline().strip().split(",")
    cols = [0] + [i for i, name in enumerate(header) if name.startswith("f_bus")]
    data = np.loadtxt(trajectory_csv, delimiter=",", skiprows=1, usecols=cols, ndmin=2)
    time, deviation = data[:, 0], np.abs(data[:, 1:] - data[0, 1:]).max(axis=1)
    end = time[-1]
    windows = [(IMPULSE_START_S, IMPULSE_START_S + WINDOW_S), (end - 2 * WINDOW_S, end - WINDOW_S),
               (end - WINDOW_S, end + 1.0)]
    inside = [deviation[(time > lo) & (time <= hi)] for lo, hi in windows]
    return tuple(float(d.max()) if d.size else math.nan for d in inside)


def plant_probe(wadc, case, gain, h, work_dir, num_generators=16):
    """The 6th-order plant's record at delay h: whether the run kept synchronism, its
    frequency envelopes and its verdicts by the "envelope" and "decay" tests."""
    run = pathlib.Path(work_dir) / f"h{h:03d}"
    run.mkdir(parents=True, exist_ok=True)
    scenario = run / "scenario.yaml"
    scenario.write_text(plant_scenario(case, gain, h, num_generators))
    result = subprocess.run([str(wadc), "simulate", str(scenario), "--out", str(run / "out"),
                             "--no-plot"], capture_output=True, text=True)
    if result.returncode not in (0, 3):  # 3: loss of synchronism or a numerical failure
        raise RuntimeError(f"wadc simulate {scenario}: exit {result.returncode}\n{result.stderr}")
    summary_path, trajectory = run / "out/summary.json", run / "out/trajectory.csv"
    summary = json.loads(summary_path.read_text()) if summary_path.exists() else {}
    first, previous, last = (frequency_envelopes(trajectory) if trajectory.exists()
                             else (math.nan,) * 3)
    completed = result.returncode == 0
    return {"h": h, "envelope": bool(completed and last < first),
            "decay": bool(completed and last < first and last < previous),
            "completed": completed,
            "failure": summary.get("failure", result.stderr.strip()[-200:] if not completed else ""),
            "envelope_first_hz": first, "envelope_previous_hz": previous, "envelope_last_hz": last}


def plant_delay_margins(wadc, case, gain, work_dir, max_steps=100, progress=None):
    """The 6th-order plant's margins by both tests, sharing their runs:
    ({criterion: (h_max in steps, status)}, probe records)."""
    num_generators = np.loadtxt(gain, delimiter=",", ndmin=2).shape[1] // STATES_PER_GENERATOR
    probe = memoized(lambda h: plant_probe(wadc, case, gain, h, work_dir, num_generators), progress)
    margins = {criterion: bisect_margin(probe, max_steps, criterion) for criterion in PLANT_CRITERIA}
    return margins, sorted(probe.records.values(), key=lambda r: r["h"])


# ---------------------------------------------------------------------------------------
# CLI
# ---------------------------------------------------------------------------------------

def print_probe(model):
    """A progress callback printing each probe of `model` to stderr."""
    def report(record):
        details = ", ".join(f"{key} {value:.3g}" if isinstance(value, float) else f"{key} {value}"
                            for key, value in record.items() if key != "h")
        print(f"  {model} h = {record['h'] * STEP_S:.2f} s: {details}", file=sys.stderr)
    return report


def margins_of(wadc, case, gain_path, models, max_steps, work):
    """{model: margin record} of one gain for the models asked ("linear", "plant")."""
    result = {}
    if "linear" in models:
        a, b = load_linear_model(wadc, case, work / "linear")
        h, status, probes = linear_delay_margin(a, b, np.loadtxt(gain_path, delimiter=",", ndmin=2),
                                                max_steps, print_probe("linear"))
        result["linear"] = dict(margin_record(h, status, max_steps), probes=probes)
    if "plant" in models:
        margins, probes = plant_delay_margins(wadc, case, gain_path, work / "plant", max_steps,
                                              print_probe("plant"))
        for criterion, (h, status) in margins.items():
            result[f"plant_{criterion}"] = margin_record(h, status, max_steps)
        result["plant_probes"] = probes
    return result


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("wadc")
    parser.add_argument("gain")
    parser.add_argument("--case", default=str(CASE))
    parser.add_argument("--models", default="linear,plant", help="linear, plant or both")
    parser.add_argument("--max-delay", type=float, default=1.0, help="search range, s")
    parser.add_argument("--work", help="folder for the model and the runs (default: a temporary one)")
    parser.add_argument("--json", action="store_true", help="print JSON")
    args = parser.parse_args()
    max_steps = int(round(args.max_delay / STEP_S))
    with tempfile.TemporaryDirectory() as tmp:
        result = margins_of(args.wadc, args.case, args.gain, args.models.split(","), max_steps,
                            pathlib.Path(args.work or tmp))
    if args.json:
        print(json.dumps(dict(gain=args.gain, **result), indent=2))
        return
    for name, record in result.items():
        if not name.endswith("probes"):
            print(f"{name}: {record['text']}")


if __name__ == "__main__":
    main()
