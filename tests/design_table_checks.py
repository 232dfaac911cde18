#!/usr/bin/python3
"""Checks of `wadc margin` and tools/design_table.py against independent models.

1. `wadc margin --models linear` (the argument principle) counts at every delay it probed
   up to 24 steps the same unstable roots as the dense eigenvalues of the delay-lifted
   system (64 (h + 1) states) built here in numpy for a shipped gain, and its margin is
   stable by them while one step more is not.
2. The delay system x_{t+1} = A1 x_t + A2 x_{t-h} is the project's channel model: a
   `wadc simulate` run of the linear plant with every link h steps late follows it step by
   step (its own SG undelayed, remote ones h steps old, zeros before the first sample).
3. design_table.risk_tolerance reads `risk: c:` in block and flow form, and None when the
   file or the field is absent.

Usage: design_table_checks.py WADC WORKDIR [GAIN]   (GAIN: default scenarios/gains/vsc-risk.csv)
"""
import json
import pathlib
import subprocess
import sys

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tools"))
import design_table  # noqa: E402

CASE = ROOT / "scenarios/cases/ieee68.yaml"
STEP_S = 0.01
STATES_PER_GENERATOR = 4
LIFTED_MAX_STEPS = 24  # 1600 lifted states: numpy's eigenvalues in seconds


def fail(msg):
    sys.exit("FAIL: " + msg)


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


def lifted_unstable_roots(a1, a2, h):
    """Eigenvalues on or outside the unit circle of the companion form of the delay system."""
    n = a1.shape[0]
    lifted = np.zeros((n * (h + 1), n * (h + 1)))
    lifted[:n, :n] += a1
    lifted[:n, n * h:] += a2
    lifted[n:, :n * h] = np.eye(n * h)
    return int(np.sum(np.abs(np.linalg.eigvals(lifted)) >= 1.0))


def check_exact_test(wadc, a, b, gain):
    a1, a2 = delay_system(a, b, np.loadtxt(gain, delimiter=",", ndmin=2))
    result = json.loads(subprocess.run(
        [wadc, "margin", str(CASE), "--gain", str(gain), "--models", "linear", "--max-delay",
         "0.4", "--json"], check=True, capture_output=True, text=True).stdout)["linear"]
    if result["status"] != "ok":
        fail(f"linear margin of the check gain: {result['status']} within 0.4 s")
    margin = result["h_max_steps"]
    probes = {p["h"]: p["unstable_roots"] for p in result["probes"]}
    if margin not in probes or margin + 1 not in probes or probes[margin] or not probes[margin + 1]:
        fail(f"margin {margin} steps without a stable probe there and an unstable one past it")
    for h in sorted(h for h in probes if h <= LIFTED_MAX_STEPS):
        lifted = lifted_unstable_roots(a1, a2, h)
        if probes[h] != lifted:
            fail(f"h = {h}: wadc margin counts {probes[h]} unstable roots, lifted eig {lifted}")
        print(f"ok: h = {h}: {lifted} unstable roots by both", file=sys.stderr)
    return margin


def linear_plant_scenario(gain, h):
    """A linear-plant run: exciter impulses on three SGs at 0.5 s, every link h steps late."""
    delays = ", ".join([f"{h * STEP_S:.2f}"] * 16)
    return "\n".join([
        f"case: {CASE}", "plant: {model: linear}", "horizon_s: 5", "step_s: 0.01",
        f"gain: {pathlib.Path(gain).resolve()}", f"channel: {{delays_s: [{delays}]}}",
        "disturbances:",
        "  - {type: impulse, channel: exciter, generators: [G1, G9, G14], amplitude: 1.0, start_s: 0.5}",
        ""])


def paper_states(trajectory_csv):
    """The 64 paper states (G<i>.x.*) of a trajectory, one row per step."""
    with open(trajectory_csv) as f:
        header = f.readline().strip().split(",")
    cols = [i for i, name in enumerate(header) if ".x." in name]
    if len(cols) != 64:
        fail(f"{trajectory_csv}: {len(cols)} paper-state columns")
    return np.loadtxt(trajectory_csv, delimiter=",", skiprows=1, usecols=cols)


def check_channel_model(wadc, a, b, gain, work, h=7):
    run = pathlib.Path(work) / "linear-plant"
    run.mkdir(parents=True, exist_ok=True)
    (run / "scenario.yaml").write_text(linear_plant_scenario(gain, h))
    subprocess.run([wadc, "simulate", str(run / "scenario.yaml"), "--out", str(run / "out"),
                    "--no-plot"], check=True, capture_output=True, text=True)
    x = paper_states(run / "out/trajectory.csv")
    a1, a2 = delay_system(a, b, np.loadtxt(gain, delimiter=",", ndmin=2))
    kick = int(round(0.5 / STEP_S))
    worst = 0.0
    for t in range(x.shape[0] - 1):
        if t == kick:
            continue  # the impulse acts over this step
        delayed = x[t - h] if t >= h else np.zeros(64)
        predicted = a1 @ x[t] + a2 @ delayed
        worst = max(worst, np.linalg.norm(x[t + 1] - predicted) / max(np.linalg.norm(x[t + 1]), 1e-12))
    if not np.abs(x).max() > 0 or worst > 1e-6:
        fail(f"linear plant with {h}-step links: relative one-step residual {worst:.3g} "
             "against the delay system")
    print(f"ok: wadc's linear plant through {h}-step links is the delay system "
          f"(relative residual {worst:.2g})", file=sys.stderr)


def check_risk_tolerance(work):
    train = pathlib.Path(work) / "train"
    train.mkdir(parents=True, exist_ok=True)
    (train / "block.yaml").write_text("design: x\nrisk:\n  lambda_max: 1e6\n  c: 6.49e-7  # x\nsgdmax: {}\n")
    (train / "flow.yaml").write_text("risk: {lambda_max: 1e6, c: 2.5e-4}\n")
    (train / "none.yaml").write_text("design: x\nrisk:\n  lambda_max: 1e6\nc: 3\n")
    saved, design_table.TRAIN = design_table.TRAIN, train
    try:
        found = [design_table.risk_tolerance(d) for d in ("block", "flow", "none", "missing", None)]
    finally:
        design_table.TRAIN = saved
    if found != [6.49e-7, 2.5e-4, None, None, None]:
        fail(f"risk_tolerance: {found}")
    print("ok: risk_tolerance", file=sys.stderr)


def main():
    wadc, work = sys.argv[1], pathlib.Path(sys.argv[2])
    gain = pathlib.Path(sys.argv[3]) if len(sys.argv) > 3 else ROOT / "scenarios/gains/vsc-risk.csv"
    work.mkdir(parents=True, exist_ok=True)
    a, b = design_table.load_linear_model(wadc, work / "linear")
    check_risk_tolerance(work)
    check_channel_model(wadc, a, b, gain, work)
    check_exact_test(wadc, a, b, gain)
    print("design table checks passed")


if __name__ == "__main__":
    main()
