#!/usr/bin/python3
"""Strict lockstep under CPU load (tests/CMakeLists.txt: launch.strict_under_load).

Runs scenarios/launch/equivalence.yaml, 4 s of it, with a 1 ms command deadline beside a
busy loop that takes one of the machine's cores:
  - strict lockstep (the default) waits for every command however late: the run equals
    `wadc simulate` byte for byte, drops nothing, and its summary says it is equivalent;
  - `launch.lockstep: deadline` gives a command later than 1 ms the fail-safe: its summary
    says equivalent exactly when nothing was dropped and no actuator went on without a
    sample, and the launch still exits 0 (the deadline run is a study, not a failure);
  - neither leaves a process or a Fast DDS shared-memory file behind.
Usage: strict_lockstep_checks.py WADC SCENARIO WORK_DIR DOMAIN
"""
import json
import pathlib
import shutil
import subprocess
import sys

from dds_test_support import absolute_paths, expect_nothing_left, expect_same_trajectory, fail, shm_files

HORIZON = "horizon_s: 4"
DEADLINE = "command_deadline_s: 0.001"


def variant(source, work, lockstep):
    """The scenario, 4 s of it with a 1 ms command deadline, in the lockstep mode given."""
    text = absolute_paths(source)
    for old, new in (("horizon_s: 20", HORIZON), ("command_deadline_s: 2.0", DEADLINE),
                     ("launch: {mode: lockstep,", f"launch: {{mode: lockstep, lockstep: {lockstep},")):
        if old not in text:
            fail(f"{source}: no '{old}' to make the test's scenario of")
        text = text.replace(old, new)
    path = work / f"{lockstep}.yaml"
    path.write_text(text)
    return path


def launch(wadc, scenario, run, domain):
    shm_before = shm_files()
    code = subprocess.run([wadc, "launch", str(scenario), "--out", str(run), "--domain", domain, "--no-plot"],
                          timeout=600).returncode
    expect_nothing_left(run, shm_before)
    return code, json.loads((run / "summary.json").read_text())


def links_down(run):
    return sum(link["steps_link_down"] for agent in run.glob("*-*.json")
               for actuator in json.loads(agent.read_text())["actuators"] for link in actuator["links"])


def main():
    wadc, source, work, domain = sys.argv[1:5]
    work = pathlib.Path(work)
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    strict, deadline = variant(pathlib.Path(source), work, "strict"), variant(pathlib.Path(source), work, "deadline")
    subprocess.run([wadc, "simulate", str(strict), "--out", str(work / "sim"), "--no-plot"], check=True,
                   stdout=subprocess.DEVNULL)
    load = subprocess.Popen([sys.executable, "-c", "while True: pass"])
    try:
        code, summary = launch(wadc, strict, work / "strict", domain)
        if code != 0:
            fail(f"strict wadc launch exited with {code}")
        grid = summary["grid_sim"]
        if grid["deadline_misses"] or not summary["equivalent"]:
            fail(f"strict run: {len(grid['deadline_misses'])} commands dropped, equivalent {summary['equivalent']}")
        expect_same_trajectory(work / "sim", work / "strict")
        print(f"strict: {len(grid['clock_holds'])} steps held past the 1 ms deadline, none dropped")

        code, summary = launch(wadc, deadline, work / "deadline", domain)
        if code != 0:
            fail(f"deadline wadc launch exited with {code}")
        misses, down = len(summary["grid_sim"]["deadline_misses"]), links_down(work / "deadline")
        if summary["equivalent"] != (misses == 0 and down == 0):
            fail(f"deadline run: {misses} commands dropped, {down} link-steps down, "
                 f"equivalent {summary['equivalent']}")
        print(f"deadline: {misses} commands dropped, {down} actuator link-steps without their sample, "
              f"equivalent {summary['equivalent']}")
    finally:
        load.kill()
        load.wait()
    print("strict lockstep checks passed")


if __name__ == "__main__":
    main()
