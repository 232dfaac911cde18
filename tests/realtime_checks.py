#!/usr/bin/python3
"""The realtime time mode (tests/CMakeLists.txt: launch.realtime).

Launches scenarios/launch/realtime.yaml (paced by the wall clock at 10 ms) and checks what
the mode fixes: the run completes every step and holds the 10 ms step (tick lateness p50
within 1 ms, p99 within one step); every state an actuator used is at least as old as its
link's configured delay (a link's state of step s is usable from step s + h_i; the delay is
applied at the receiver in simulation steps, so "the freshest sample it holds" is the
freshest its link has delivered); the PMU-to-actuator latency is reported; nothing is left
behind.
Usage: realtime_checks.py WADC SCENARIO WORK_DIR DOMAIN
"""
import json
import pathlib
import shutil
import subprocess
import sys

from dds_test_support import completed_run, expect_nothing_left, fail, shm_files


def main():
    wadc, scenario, work, domain = sys.argv[1:5]
    work = pathlib.Path(work)
    shutil.rmtree(work, ignore_errors=True)
    shm_before = shm_files()
    code = subprocess.run([wadc, "launch", scenario, "--out", str(work), "--domain", domain, "--no-plot"],
                          timeout=300).returncode
    if code != 0:
        fail(f"wadc launch exited with {code}")
    grid = completed_run(work, 1000)
    rt = grid["realtime"]
    # Holding the step: the median tick within a tenth of a step, 99 % within one step (a
    # loop that fell behind would be late by steps, and later and later).
    if rt["tick_lateness_ms_p50"] > 1.0 or rt["tick_lateness_ms_p99"] > 10.0:
        fail(f"the loop did not hold the 10 ms step: tick lateness p50 {rt['tick_lateness_ms_p50']} ms, "
             f"p99 {rt['tick_lateness_ms_p99']} ms")
    print(f"tick lateness p50 {rt['tick_lateness_ms_p50']:.3f} ms, p99 {rt['tick_lateness_ms_p99']:.3f} ms; "
          f"command age p50 {rt['command_age_steps_p50']:.0f}, p99 {rt['command_age_steps_p99']:.0f} steps")
    links = 0
    for report in work.glob("*-*.json"):
        agent = json.loads(report.read_text())
        lat = agent["pmu_to_actuator_latency_ms"]
        if agent["actuators"]:
            print(f"{agent['agent']}: PMU-to-actuator latency p50 {lat['p50']:.3f} ms, p99 {lat['p99']:.3f} ms")
        for actuator in agent["actuators"]:
            if actuator["steps_commanded"] < 1000:
                fail(f"{actuator['node']} commanded {actuator['steps_commanded']} steps")
            for link in actuator["links"]:
                links += 1
                own = link["generator"] + ".dV" == actuator["node"]
                if not own and link["min_age_s"] < link["delay_s"] - 1e-9:
                    fail(f"{actuator['node']} used {link['generator']}'s state {link['min_age_s']} s old, "
                         f"younger than its link delay {link['delay_s']} s")
    print(f"{links} links: every state used at least as old as its link's delay")
    expect_nothing_left(work, shm_before)
    print("realtime checks passed")


if __name__ == "__main__":
    main()
