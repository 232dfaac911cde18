#!/usr/bin/python3
"""End-to-end checks of the wadc command's JSON and file outputs (run by ctest).

Usage: cli_checks.py WADC CASE WORKDIR
"""
import json
import os
import subprocess
import sys


def run(*args):
    return subprocess.run(args, check=True, capture_output=True, text=True).stdout


def fail(msg):
    sys.exit("FAIL: " + msg)


def check_powerflow(wadc, case):
    pf = json.loads(run(wadc, "powerflow", case, "--json"))
    if not pf["converged"] or pf["max_mismatch"] > 1e-10:
        fail(f"power flow: converged {pf['converged']}, mismatch {pf['max_mismatch']}")
    buses = pf["buses"]
    if len(buses) != 68:
        fail(f"power flow: {len(buses)} buses")
    load = sum(b["p_load"] for b in buses)
    losses = sum(b["p_gen"] + b["p_vsc"] - b["p_load"] for b in buses)
    if not 0 < losses < 0.05 * load:
        fail(f"power flow: losses {losses} pu for a load of {load} pu")
    slack = next(b for b in buses if b["bus"] == 13)
    if slack["va_deg"] != 0.0:
        fail("power flow: the slack G13 is not the angle reference")


def check_modes(wadc, case):
    modes = json.loads(run(wadc, "modes", case, "--json"))["modes"]
    if any(m["imag"] < 0 for m in modes):
        fail("modes: a mode with imag < 0")
    if [m["freq_hz"] for m in modes] != sorted(m["freq_hz"] for m in modes):
        fail("modes: not sorted by frequency")
    inter = [m for m in modes if 0.3 <= m["freq_hz"] <= 0.8 and abs(m["damping"]) < 0.1
             and m["swings"] and m["against"]]
    if len(inter) != 4:
        fail(f"modes: {len(inter)} lightly damped swing modes in 0.3-0.8 Hz, expected 4")
    for m in modes:
        if abs(sum(m["participation"].values()) - 1.0) > 1e-9:
            fail("modes: participation factors do not sum to 1")


def read_csv(path):
    with open(path) as f:
        return [[float(x) for x in line.split(",")] for line in f if line.strip()]


def check_linearize(wadc, case, workdir):
    out = os.path.join(workdir, "linear")
    run(wadc, "linearize", case, "--out", out)
    meta = json.load(open(os.path.join(out, "model.json")))
    a, b = read_csv(os.path.join(out, "A.csv")), read_csv(os.path.join(out, "B.csv"))
    if (len(a), len(a[0]), len(b), len(b[0])) != (64, 64, 64, 19):
        fail("linearize: A is not 64x64 or B not 64x19")
    if len(meta["states"]) != 64 or len(meta["inputs"]) != 19 or meta["dt_s"] != 0.01:
        fail("linearize: model.json names or dt")
    # d(delta)/dt = omega with omega in rad/s: over one step delta_i moves by ~dt per omega_i.
    if abs(a[0][1] - 0.01) > 1e-4:
        fail(f"linearize: A[delta1, omega1] = {a[0][1]}, expected about dt = 0.01")


def check_lqr_cost(wadc, case, workdir):
    """`wadc cost` and `wadc lqr --r-vsc` weigh alike: the DARE gain of R = diag(I, 0.5 I)
    costs, at those weights, no more than the gain of R = I or than any other gain, for any
    x0 covariance; K = 0 leaves the open loop's unstable modes."""
    def gain(path, *weights):
        run(wadc, "lqr", case, "--r", "1", *weights, "--out", path)
        return path

    def cost(path):
        return json.loads(run(wadc, "cost", case, "--gain", path, "--r-vsc", "0.5", "--json"))

    best = cost(gain(os.path.join(workdir, "lqr_r_vsc_0.5.csv"), "--r-vsc", "0.5"))
    other = cost(gain(os.path.join(workdir, "lqr_r_vsc_1.csv")))
    if not (best["stable"] and other["stable"]) or not best["cost"] < other["cost"]:
        fail(f"cost: the r_vsc = 0.5 DARE gain costs {best['cost']} at its own weights, the "
             f"R = I gain {other['cost']}")
    if abs(best["changeable"] - (best["cost"] - best["fixed_x0Qx0"])) > 1e-9 * best["cost"]:
        fail("cost: changeable is not the cost less x0'Q x0")
    zero = os.path.join(workdir, "zero_gain.csv")
    with open(zero, "w") as f:
        f.write("\n".join([",".join(["0"] * 64)] * 16) + "\n")
    open_loop = cost(zero)
    if open_loop["stable"] or not open_loop["unstable_growth_rate_per_s"] > 0:
        fail(f"cost: K = 0 gives {open_loop}")


def main():
    wadc, case, workdir = sys.argv[1:4]
    os.makedirs(workdir, exist_ok=True)
    check_powerflow(wadc, case)
    check_modes(wadc, case)
    check_linearize(wadc, case, workdir)
    check_lqr_cost(wadc, case, workdir)
    print("cli checks passed")


if __name__ == "__main__":
    main()
