#!/usr/bin/python3
"""An attack over DDS equals the attack in one process (ctest: launch.attack_equivalence).

Runs `wadc simulate` and `wadc launch` (lockstep, 9 processes) of a scenario with attacks
(scenarios/attacks/attack-replay.yaml: area 2's PMU streams replayed 1 s late), then checks:
  - the two trajectory.csv are the same to the last digit;
  - every agent whose gain uses an attacked stream counted the samples the attack touched on
    that link, and only on the attacked links;
  - nothing is left behind.
Usage: attack_launch_checks.py WADC SCENARIO WORK_DIR DOMAIN
"""
import json
import pathlib
import shutil
import subprocess
import sys

from dds_test_support import expect_nothing_left, fail, shm_files

ATTACKED = {"G10", "G11", "G12", "G13"}


def main():
    wadc, scenario, work, domain = sys.argv[1], sys.argv[2], pathlib.Path(sys.argv[3]), sys.argv[4]
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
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
    for report in sorted((work / "launch").glob("*-*.json")):
        for actuator in json.loads(report.read_text())["actuators"]:
            for link in actuator["links"]:
                attacked = link["samples_attacked"]
                own = actuator["node"].startswith(link["generator"] + ".")
                if link["generator"] in ATTACKED and not own and attacked == 0:
                    fail(f"{actuator['node']}: no sample of attacked {link['generator']} counted")
                if (link["generator"] not in ATTACKED or own) and attacked != 0:
                    fail(f"{actuator['node']}: {attacked} samples of {link['generator']} counted as attacked")
                touched += attacked
    print(f"the actuators counted {touched} attacked samples, on the attacked links only")
    print("attack launch checks passed")


if __name__ == "__main__":
    main()
