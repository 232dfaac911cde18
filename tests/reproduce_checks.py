#!/usr/bin/python3
"""`wadc reproduce` end to end on a small profile (2 scenarios per set, no DDS): every
output in place; the sets paired (sets/<set>/index.csv: scenario n the same draws in every
set); a second run resumes and redoes nothing; a test scenario's file, rerun by
`wadc simulate` with a design's gain, gives the costs the sweep recorded.
With a DDS domain (1 scenario per set): the worst scenario's run over DDS in lockstep equals
the in-process run, and the realtime run with the links emulated completes.

usage: reproduce_checks.py WADC OUT_DIR [DOMAIN]
"""
import csv
import json
import pathlib
import shutil
import subprocess
import sys

import yaml

import dds_test_support


def reproduce(wadc, out, *options):
    subprocess.run([wadc, "reproduce", "--profile", "quick", "--out", str(out), *options], check=True)
    return json.loads((out / "manifest.json").read_text())


def check_dds(wadc, out, domain):
    before = dds_test_support.shm_files()
    reproduce(wadc, out, "--scenarios", "1", "--domain", domain, "--no-report")
    runs = {r["run"]: r for r in rows(out / "dds.csv")}
    assert set(runs) == {"in-process", "lockstep", "realtime"}, runs
    for column in ["msfd_coi_hz2", "peak_bus3_hz"]:
        ours, theirs = float(runs["in-process"][column]), float(runs["lockstep"][column])
        assert abs(ours - theirs) <= 1e-9 * abs(ours), f"{column}: in-process {ours}, lockstep {theirs}"
    assert runs["realtime"]["completed"] == "1", runs["realtime"]
    left = dds_test_support.shm_files() - before
    assert not left, f"shared memory left: {sorted(left)}"


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


DELAY_BOUNDS_S = (0.02, 0.06, 0.10, 0.15, 0.20, 0.25, 0.30)  # up to and past the margins


def check_outputs(out):
    for name in ["report.md", "claims.csv", "modes.csv", "rc.csv", "curves/no-wadc.json"]:
        assert (out / name).is_file(), f"{name} missing"
    for fig in [f"fig{n}" for n in range(3, 15)] + ["regime-map"]:
        assert (out / "figures" / f"{fig}.png").is_file(), f"{fig}.png missing"
    delay = rows(out / "results" / "delay.csv")
    designs = {r["design"] for r in delay}
    # Every design the study file's delay study names (all their gains are shipped).
    study = yaml.safe_load((out / "study.yaml").read_text())
    expected = set(next(s for s in study["studies"] if s["name"] == "delay")["designs"])
    assert designs == expected, designs
    assert {float(r["level"]) for r in delay} == set(DELAY_BOUNDS_S), delay
    assert len(delay) == len(DELAY_BOUNDS_S) * 2 * len(expected), len(delay)
    assert not list(out.rglob("*.tmp")) and not list(out.rglob("*.partial")), "half-written files left"


def numbers(cell):
    return [float(x) for x in cell.split(";")] if cell else []


def check_pairing(out):
    """Common random numbers: scenario n of every set has the same disturbance seed and
    links' u (index.csv), each delay u h_max on the step grid, and the operating-point
    sets the same lines out and perturbations in proportion to their level."""
    step = 0.01
    sets = {d.name: {r["scenario"]: r for r in rows(d / "index.csv") if not r["excluded"]}
            for d in (out / "sets").iterdir()}
    first = sets["delay-0.02"]
    assert first and all(len(numbers(r["delay_u"])) == 16 for r in first.values()), first
    assert len({r["seed"] for r in first.values()}) == len(first), "one disturbance each"
    for name, scenarios in sets.items():
        for n, r in scenarios.items():
            assert (r["seed"], r["delay_u"]) == (first[n]["seed"], first[n]["delay_u"]), \
                f"{name}/{n} is not {n} of delay-0.02"
            h = float(r["max_delay_s"])
            for u, d in zip(numbers(r["delay_u"]), numbers(r["delays_s"])):
                assert 0 <= u < 1 and abs(d - round(u * h / step) * step) < 1e-9, (name, n, u, d)
    ops = {name: s for name, s in sets.items() if name.startswith("op-")}
    for n in set.intersection(*(set(s) for s in ops.values())):
        assert len({s[n]["branches_out"] for s in ops.values()}) == 1, f"lines out of {n}"
        scaled = [[e / float(name[3:]) for e in numbers(s[n]["vsc_power_percent"])]
                  for name, s in ops.items()]
        assert all(abs(a - b) < 1e-5 for w in scaled for a, b in zip(w, scaled[0])), (n, scaled)


def check_rerun(wadc, root, out):
    """The sweep's row of VSC on delay-0.10/s000 equals `wadc simulate` of the set's file."""
    row = next(r for r in rows(out / "results" / "delay.csv")
               if r["set"] == "delay-0.10" and r["scenario"] == "s000" and r["design"] == "VSC")
    scenario = out / "sets" / "delay-0.10" / "s000.yaml"
    rerun = out / "rerun.yaml"
    text = scenario.read_text().replace("case: ", f"case: {scenario.parent}/", 1)
    rerun.write_text(text + f"gain: {root / 'scenarios' / 'gains' / 'vsc.csv'}\n")
    subprocess.run([wadc, "simulate", str(rerun), "--out", str(out / "rerun"), "--no-plot"], check=True)
    m = json.loads((out / "rerun" / "summary.json").read_text())["measures"]
    for ours, theirs in [("state_cost", m["state_cost"]), ("msfd_coi_hz2", m["msfd_coi_hz2"])]:
        recorded = float(row[ours])
        assert abs(recorded - theirs) <= 1e-9 * abs(theirs), f"{ours}: sweep {recorded}, simulate {theirs}"


def main():
    wadc, out = sys.argv[1], pathlib.Path(sys.argv[2])
    root = pathlib.Path(__file__).resolve().parents[1]
    shutil.rmtree(out, ignore_errors=True)
    if len(sys.argv) > 3:
        check_dds(wadc, out, sys.argv[3])
        shutil.rmtree(out, ignore_errors=True)
        print("reproduce checks passed")
        return
    first = reproduce(wadc, out, "--scenarios", "2", "--no-dds")
    check_outputs(out)
    check_pairing(out)
    assert sum(s.get("ran_now", 0) for s in first["sweeps"].values()) > 0
    second = reproduce(wadc, out, "--scenarios", "2", "--no-dds")
    redone = {k: s["ran_now"] for k, s in second["sweeps"].items() if s.get("ran_now")}
    assert not redone, f"the second run redid {redone}"
    check_rerun(wadc, root, out)
    other = subprocess.run([wadc, "reproduce", "--scenarios", "3", "--no-dds", "--out", str(out)],
                           capture_output=True, text=True)
    said = other.stdout + other.stderr
    assert other.returncode == 2 and "give another --out" in said, said
    shutil.rmtree(out, ignore_errors=True)
    print("reproduce checks passed")


if __name__ == "__main__":
    main()
