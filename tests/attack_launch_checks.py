#!/usr/bin/python3
"""An attack over DDS equals the attack in one process (ctest: launch.attack_equivalence).

Runs `wadc simulate` and `wadc launch` (lockstep, 9 processes) of a scenario with attacks
(scenarios/attacks/attack-replay.yaml: area 2's PMU streams replayed 1 s late) and, added
here, a wait time of 0.08 s (`sample_checks.wait_time_s`), which refuses the samples of the
links drawn slower than that as stale; then checks:
  - the two trajectory.csv are the same to the last digit;
  - every agent whose gain uses an attacked stream counted the samples the attack touched on
    that link, and only on the attacked links;
  - what the agents counted (attacked, refused by each check) sums to `wadc simulate`'s
    counts, and the launch's summary has that sum: the same receivers' models, in 9
    processes or one;
  - nothing is left behind.
Usage: attack_launch_checks.py WADC SCENARIO WORK_DIR DOMAIN
"""
import json
import pathlib
import shutil
import subprocess
import sys

from dds_test_support import absolute_paths, expect_nothing_left, fail, shm_files

ATTACKED = {"G10", "G11", "G12", "G13"}


def with_wait_time(source, work):
    text = absolute_paths(source)
    checks = "sample_checks: {max_abs: [3.2, 10.0, 1.0, 10.0]}"
    if checks not in text:
        fail(f"{source} has no '{checks}' line to add the wait time to")
    path = work / "attack-with-wait-time.yaml"
    path.write_text(text.replace(checks, checks[:-1] + ", wait_time_s: 0.08}"))
    return str(path)


def main():
    wadc, scenario, work, domain = sys.argv[1], sys.argv[2], pathlib.Path(sys.argv[3]), sys.argv[4]
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    scenario = with_wait_time(pathlib.Path(scenario), work)
    subprocess.run([wadc, "simulate", scenario, "--out", str(work / "simulate"), "--no-plot"], check=True,
                   capture_output=True)
    shm_before = shm_files()
    subprocess.run([wadc, "launch", scenario, "--out", str(work / "launch"), "--domain", domain, "--no-plot"],
                   check=True, capture_output=True, timeout=600)
    expect_nothing_left(work / "launch", shm_before)
    a = (work / "simulate/trajectory.csv").read_text()
    b = (work / "launch/trajectory.csv").read_text()
    if a != b:
        rows = [k for k, (x, y) in enumerate(zip(a.splitlines(), b.splitlines())) if x != y]
        fail(f"the trajectories differ from row {rows[0] if rows else len(a.splitlines())} on")
    print(f"launch == simulate under attack: {len(a.splitlines()) - 1} rows the same")
    touched = 0
    refused = {"out_of_bounds": 0, "too_fast": 0, "stale": 0}
    for report in sorted((work / "launch").glob("*-*.json")):
        for actuator in json.loads(report.read_text())["actuators"]:
            for link in actuator["links"]:
                for check in refused:
                    refused[check] += link["samples_refused"][check]
                attacked = link["samples_attacked"]
                own = actuator["node"].startswith(link["generator"] + ".")
                if link["generator"] in ATTACKED and not own and attacked == 0:
                    fail(f"{actuator['node']}: no sample of attacked {link['generator']} counted")
                if (link["generator"] not in ATTACKED or own) and attacked != 0:
                    fail(f"{actuator['node']}: {attacked} samples of {link['generator']} counted as attacked")
                touched += attacked
    print(f"the actuators counted {touched} attacked samples, on the attacked links only")
    in_process = json.loads((work / "simulate/summary.json").read_text())["wams"]
    if in_process != {"samples_attacked": touched, "samples_refused": refused}:
        fail(f"the agents counted {touched} attacked and refused {refused}; wadc simulate {in_process}")
    launched = json.loads((work / "launch/summary.json").read_text())["wams"]
    if launched != in_process:
        fail(f"wadc launch's summary counts {launched}, wadc simulate's {in_process}")
    if refused["stale"] == 0:
        fail("no sample was refused as stale: the wait time was not applied")
    print(f"wadc simulate counted the same: {in_process}")
    print("attack launch checks passed")


if __name__ == "__main__":
    main()
