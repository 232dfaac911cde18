#!/usr/bin/python3
"""Checks of tools/delay_margin.py and tools/design_table.py against independent models.

1. The exact linear test (argument principle) counts the same unstable roots as the
   dense eigenvalues of the delay-lifted system (64 (h + 1) states) for a shipped gain, at
   small delays and on both sides of its margin.
2. The delay system x_{t+1} = A1 x_t + A2 x_{t-h} is the project's channel model: a
   `wadc simulate` run of the linear plant with every link h steps late follows it step by
   step (its own SG undelayed, remote ones h steps old, zeros before the first sample).
3. design_table.risk_tolerance reads `risk: c:` in block and flow form, and None when the
   file or the field is absent.

Usage: design_table_checks.py WADC WORKDIR [GAIN]   (GAIN: default scenarios/gains/vsc-risk.csv)
"""
import pathlib
import subprocess
import sys

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tools"))
import delay_margin  # noqa: E402
import design_table  # noqa: E402

CASE = ROOT / "scenarios/cases/ieee68.yaml"


def fail(msg):
    sys.exit("FAIL: " + msg)


def lifted_unstable_roots(a1, a2, h):
    """Eigenvalues on or outside the unit circle of the companion form of the delay system."""
    n = a1.shape[0]
    lifted = np.zeros((n * (h + 1), n * (h + 1)))
    lifted[:n, :n] += a1
    lifted[:n, n * h:] += a2
    lifted[n:, :n * h] = np.eye(n * h)
    return int(np.sum(np.abs(np.linalg.eigvals(lifted)) >= 1.0))


def check_exact_test(a, b, k):
    a1, a2 = delay_margin.delay_system(a, b, k)
    margin, status, _ = delay_margin.linear_delay_margin(a, b, k, max_steps=40)
    if status != "ok":
        fail(f"linear margin of the check gain: {status} within 0.4 s")
    for h in sorted({1, 3, 8, margin, margin + 1}):
        exact = delay_margin.unstable_root_count(a1, a2, h)
        lifted = lifted_unstable_roots(a1, a2, h)
        if exact != lifted:
            fail(f"h = {h}: argument principle counts {exact} unstable roots, lifted eig {lifted}")
        print(f"ok: h = {h}: {exact} unstable roots by both", file=sys.stderr)
    return margin


def linear_plant_scenario(gain, h):
    """A linear-plant run: exciter impulses on three SGs at 0.5 s, every link h steps late."""
    delays = ", ".join([f"{h * delay_margin.STEP_S:.2f}"] * 16)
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
    a1, a2 = delay_margin.delay_system(a, b, np.loadtxt(gain, delimiter=",", ndmin=2))
    kick = int(round(0.5 / delay_margin.STEP_S))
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
    a, b = delay_margin.load_linear_model(wadc, CASE, work / "linear")
    k = np.loadtxt(gain, delimiter=",", ndmin=2)
    check_risk_tolerance(work)
    check_channel_model(wadc, a, b, gain, work)
    check_exact_test(a, b, k)
    print("design table checks passed")


if __name__ == "__main__":
    main()
