#!/usr/bin/python3
"""Killing an agent mid-run (tests/CMakeLists.txt: launch.agent_fault).

Launches scenarios/launch/agent_fault.yaml, kills area_agent --area 3 with SIGKILL once the
run is past step 500, starts it again by hand 3.5 s later (after the dead one's discovery lease), and checks:
  - the launch still completes the horizon and exits 0;
  - grid_sim saw only G14.dV miss deadlines, in one gap, and took it back, and saw its
    command writer lose liveliness;
  - the agents that read area 3's PMU frames (areas 2 and 4) saw its links miss their deadline QoS;
  - the restarted agent joined at a later step, got the current policy and commanded
    until the end;
  - the run kept its pace after the restart (the last 1000 steps no more than 4x slower
    than those before the kill);
  - nothing is left behind: no process of the run, no Fast DDS shared-memory file;
  - Ctrl-C on a second launch stops every process, keeps the results so far, exits 130.
Usage: fault_checks.py WADC AREA_AGENT SCENARIO WORK_DIR DOMAIN
"""
import json
import os
import pathlib
import shutil
import signal
import subprocess
import sys
import time

from dds_test_support import completed_run, expect_nothing_left, fail, shm_files

KILL_AFTER_STEP = 500  # leaves 4 blocks of 100 steps before the kill to measure the pace




def progress(run):
    try:
        return int((run / "progress").read_text().split()[0])
    except (OSError, ValueError, IndexError):
        return 0


def wait_for(predicate, timeout_s, what):
    deadline = time.time() + timeout_s
    while not predicate():
        if time.time() > deadline:
            fail(f"timed out waiting for {what}")
        time.sleep(0.05)


def main():
    wadc, area_agent, scenario, work, domain = sys.argv[1:6]
    work = pathlib.Path(work)
    shutil.rmtree(work, ignore_errors=True)
    run = work / "run"
    shm_before = shm_files()
    launch = subprocess.Popen([wadc, "launch", scenario, "--out", str(run), "--domain", domain, "--no-plot"])
    wait_for(lambda: progress(run) >= KILL_AFTER_STEP, 120, f"step {KILL_AFTER_STEP}")
    victim = subprocess.run(["pgrep", "-f", f"area_agent {scenario} --run-dir {run} .*--area 3"],
                            capture_output=True, text=True).stdout.split()
    if len(victim) != 1:
        fail(f"expected one area_agent --area 3, found {victim}")
    os.kill(int(victim[0]), signal.SIGKILL)
    killed_at = progress(run)
    print(f"killed area-3 (pid {victim[0]}) at step {killed_at}")
    # Start it again once the others' discovery has dropped the dead participant (its 3 s
    # lease): a new participant on the dead one's ports before that missed the durable
    # policy and clock in one run of four.
    time.sleep(3.5)
    restarted = subprocess.Popen([area_agent, scenario, "--run-dir", str(run), "--domain", domain,
                                  "--area", "3"], stdout=open(work / "restarted.log", "w"),
                                 stderr=subprocess.STDOUT)
    code = launch.wait(timeout=600)
    restarted_code = restarted.wait(timeout=60)
    if code != 0:
        fail(f"wadc launch exited with {code}")
    if restarted_code != 0:
        fail(f"the restarted agent exited with {restarted_code}")

    grid = completed_run(run, 6000)
    misses = grid["deadline_misses"]
    nodes = {m["node"] for m in misses}
    if nodes != {"G14.dV"}:
        fail(f"expected deadline misses of G14.dV only, got {sorted(nodes)}")
    steps = sorted(m["step"] for m in misses)
    if steps[-1] - steps[0] + 1 != len(steps):
        fail(f"G14.dV missed steps {steps[0]}..{steps[-1]} with holes: not one gap")
    print(f"G14.dV held over steps {steps[0]}..{steps[-1]} ({len(steps)} steps)")
    if "G14.dV is back" not in (run / "logs" / "grid_sim.log").read_text():
        fail("grid_sim never took G14.dV back")
    joined = [line for line in (work / "restarted.log").read_text().splitlines() if "joined the run at step" in line]
    if not joined:
        fail("the restarted agent did not join a running run")
    join_step = int(joined[0].rsplit(" ", 1)[1])
    report = json.loads((run / "area-3.json").read_text())
    actuator = report["actuators"][0]
    if report["run_end"] != "horizon reached" or actuator["policy_version"] != 1:
        fail(f"restarted agent: {report['run_end']!r}, policy version {actuator['policy_version']}")
    if actuator["steps_commanded"] != 6000 or join_step <= killed_at:
        fail(f"restarted agent joined at {join_step}, commanded up to {actuator['steps_commanded']}")
    print(f"restarted area-3 joined at step {join_step} with policy version 1")
    # grid_sim saw its command writer lose liveliness (the topic's QoS), and come back.
    changes = grid["command_liveliness_changes"]
    lost = [c for before, c in zip(changes, changes[1:]) if c["alive"] < before["alive"] or c["not_alive"] > 0]
    if not lost:
        fail(f"grid_sim saw no command writer lose liveliness: {grid['command_liveliness_changes']}")
    print(f"grid_sim saw a command writer lose liveliness at step {lost[0]['step']}")
    # Its PMUs were silent for 3.5 s, past the links' 1 s deadline: the readers of area 3's
    # frames saw it (area 2 reads every area, area 4 its neighbour 3; area 1 and V1 do not
    # subscribe to area 3 at all, and saw a miss only when the run's 1 s stall crossed theirs).
    misses = {a: json.loads((run / f"{a}.json").read_text())["pmu_deadline_misses"] for a in ("area-2", "area-4")}
    if min(misses.values()) < 1:
        fail(f"no PMU deadline missed while area-3 was down: {misses}")
    print(f"PMU deadline misses seen while area-3 was down: {misses}")
    check_pace(grid["pace"], killed_at)

    # The agent started by hand outlived the launcher's clean-up: what it and the killed one
    # left is cleaned up by hand (docs/distributed-run.md), the way the launcher does it.
    subprocess.run([wadc, "shm-clean", "--domain", domain], check=True)
    expect_nothing_left(run, shm_before)
    interrupt(wadc, scenario, work / "interrupted", domain)
    print("fault checks passed")



def check_pace(pace, killed_at):
    """The run keeps its pace after the restart. A reliable writer that kept one sample
    for good when the killed reader left sent GAPs over a hole growing by a sample a step,
    which every reader walked: the run slowed steadily to 300 ms a step, 60 times its pace
    (comm/participant.hpp, HistoryRelease). A ratio within the run, with room for a loaded
    machine."""
    wall = [0.0] + pace["wall_s"]
    blocks = [b - a for a, b in zip(wall, wall[1:])]
    before = sorted(blocks[1:killed_at // pace["every_steps"]])  # after the start-up block
    last = blocks[-10:]
    ratio = (sum(last) / len(last)) / before[len(before) // 2]
    print(f"pace: {before[len(before) // 2]:.2f} s per {pace['every_steps']} steps before the kill, "
          f"{sum(last) / len(last):.2f} s over the last {len(last)} blocks ({ratio:.1f}x)")
    if ratio > 4:
        fail(f"the run slowed {ratio:.1f}x after the restart")


def interrupt(wadc, scenario, run, domain):
    """Ctrl-C on wadc launch: every process stops, results so far are written, nothing left."""
    shm_before = shm_files()
    launch = subprocess.Popen([wadc, "launch", scenario, "--out", str(run), "--domain", domain, "--no-plot"])
    wait_for(lambda: progress(run) >= 200, 120, "step 200")
    launch.send_signal(signal.SIGINT)
    code = launch.wait(timeout=60)
    if code != 130:
        fail(f"interrupted wadc launch exited with {code}, expected 130")
    grid = json.loads((run / "grid_sim.json").read_text())
    if not grid["failure"].startswith("stopped by a signal") or grid["steps"] < 200:
        fail(f"interrupted run: {grid['steps']} steps, {grid['failure']!r}")
    if not (run / "trajectory.csv").exists():
        fail("interrupted run wrote no trajectory")
    expect_nothing_left(run, shm_before)
    print(f"interrupted at step {grid['steps']}: stopped cleanly")


if __name__ == "__main__":
    main()
