#!/usr/bin/python3
"""A wait time in realtime, on the agents' clocks (ctest: launch.wait_time).

Launches scenarios/launch/realtime-emulated-links.yaml (realtime, the WAMS links' delays
drawn in [0, 0.1] s and emulated in each receiver's transport) at its operating point for
3 s with `sample_checks.wait_time_s: 0.05`. The delays being on the wire, an agent checks a
sample's age on arrival alone, by its own clock: one that reaches it more than 0.05 s after
its PMU sent it is refused as stale. So, per actuator and remote link its gain uses:
  - a link slower than the wait time by more than a step: every sample refused, no state
    ever held (the operating point instead);
  - a link faster than it by more than two steps: a few refusals at most (a sample the
    machine's load held up), states held, on average younger than the wait time;
  - its own SG (measured locally; its area's frames come late all the same): never refused;
  - both kinds of link occur, and nothing is left behind.
Usage: wait_time_checks.py WADC SCENARIO WORK_DIR DOMAIN
"""
import json
import pathlib
import shutil
import subprocess
import sys

from dds_test_support import absolute_paths, completed_run, expect_nothing_left, fail, shm_files

WAIT_S = 0.05
STEP_S = 0.01
HORIZON_S = 3


def scenario_for(source, work):
    text = absolute_paths(source).replace("horizon_s: 10", f"horizon_s: {HORIZON_S}")
    if "disturbances:" not in text:
        fail(f"{source}: no disturbances section to leave out")
    text = text[:text.index("disturbances:")]  # the operating point: ages, not states, matter
    path = work / "wait-time.yaml"
    path.write_text(text + f"sample_checks: {{wait_time_s: {WAIT_S}}}\n")
    return path


def main():
    wadc, source, work, domain = sys.argv[1], pathlib.Path(sys.argv[2]), pathlib.Path(sys.argv[3]), sys.argv[4]
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    scenario = scenario_for(source, work)
    shm_before = shm_files()
    run = work / "run"
    code = subprocess.run([wadc, "launch", str(scenario), "--out", str(run), "--domain", domain, "--no-plot"],
                          timeout=300).returncode
    if code != 0:
        fail(f"wadc launch exited with {code}")
    completed_run(run, int(HORIZON_S / STEP_S))
    slow = fast = 0
    for report in sorted(run.glob("*-*.json")):
        for actuator in json.loads(report.read_text())["actuators"]:
            for link in actuator["links"]:
                stale = link["samples_refused"]["stale"]
                where = f"{actuator['node']}: {link['generator']} ({link['delay_s']:.3f} s)"
                if actuator["node"].startswith(link["generator"] + "."):
                    if stale:
                        fail(f"{where}: its own SG's samples refused as stale ({stale})")
                elif link["delay_s"] > WAIT_S + STEP_S:
                    slow += 1
                    if stale < 0.9 * link["steps_used"] or link["max_age_s"] != 0.0:
                        fail(f"{where}: slower than the wait time, yet {stale} refused of "
                             f"{link['steps_used']} steps and a state held {link['max_age_s']} s old")
                elif link["delay_s"] < WAIT_S - 2 * STEP_S:
                    fast += 1
                    if stale > 0.05 * link["steps_used"] or link["mean_age_s"] >= WAIT_S:
                        fail(f"{where}: faster than the wait time, yet {stale} refused of "
                             f"{link['steps_used']} steps, the states used {link['mean_age_s']} s old on average")
    if slow == 0 or fast == 0:
        fail(f"the draw gave {slow} links slower and {fast} faster than the wait time: both are needed")
    print(f"{slow} links slower than the {WAIT_S} s wait time refused throughout; {fast} faster ones held")
    expect_nothing_left(run, shm_before)
    print("wait time checks passed")


if __name__ == "__main__":
    main()
