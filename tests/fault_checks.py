#!/usr/bin/python3
"""Killing an agent mid-run (tests/CMakeLists.txt: launch.agent_fault, launch.agent_fault_deadline).

Launches scenarios/launch/agent_fault.yaml, kills area_agent --area 3 with SIGKILL once the
run is past step 500, starts it again by hand 3.5 s later (after the dead one's discovery lease), and checks:
  - the launch still completes the horizon and exits 0;
  - strict lockstep (the scenario's): grid_sim held the clock at the kill until the restarted
    agent caught up, sent it the steps its channels hold again, dropped no command, and the
    run ends with the trajectory of `wadc simulate` of the scenario, byte for byte; the
    summary says it is equivalent;
  - `launch.lockstep: deadline` (LOCKSTEP deadline): grid_sim saw only G14.dV miss deadlines,
    in one gap, and took it back; the agents that read area 3's PMU frames (areas 2 and 4)
    saw its links miss their deadline QoS;
  - grid_sim saw area 3's command writer lose liveliness;
  - the restarted agent joined the run, got the current policy and commanded until the end;
  - the run kept its pace after the restart (the last 1000 steps no more than 4x slower
    than those before the kill);
  - nothing is left behind: no process of the run, no Fast DDS shared-memory file;
  - strict: Ctrl-C on a second launch stops every process, keeps the results so far, exits 130.
Usage: fault_checks.py WADC AREA_AGENT SCENARIO WORK_DIR DOMAIN [strict|deadline]
"""
import json
import os
import pathlib
import shutil
import signal
import subprocess
import sys
import time

from dds_test_support import (absolute_paths, completed_run, expect_nothing_left, expect_same_trajectory,
                              fail, shm_files)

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
    lockstep = sys.argv[6] if len(sys.argv) > 6 else "strict"
    work = pathlib.Path(work)
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    if lockstep == "deadline":
        scenario = deadline_variant(pathlib.Path(scenario), work)
    run = work / "run"
    shm_before = shm_files()
    launch = subprocess.Popen([wadc, "launch", scenario, "--out", str(run), "--domain", domain, "--no-plot"])
    killed_at, restarted = kill_and_restart(area_agent, scenario, run, work, domain)
    code = launch.wait(timeout=600)
    restarted_code = restarted.wait(timeout=60)
    if code != 0:
        fail(f"wadc launch exited with {code}")
    if restarted_code != 0:
        fail(f"the restarted agent exited with {restarted_code}")

    grid = completed_run(run, 6000)
    join_step = check_restarted(work, run)
    if lockstep == "strict":
        check_strict(wadc, scenario, work, run, grid, killed_at, join_step)
    else:
        check_deadline(run, grid, killed_at, join_step)
    # grid_sim saw its command writer lose liveliness (the topic's QoS), and come back.
    changes = grid["command_liveliness_changes"]
    lost = [c for before, c in zip(changes, changes[1:]) if c["alive"] < before["alive"] or c["not_alive"] > 0]
    if not lost:
        fail(f"grid_sim saw no command writer lose liveliness: {grid['command_liveliness_changes']}")
    print(f"grid_sim saw a command writer lose liveliness at step {lost[0]['step']}")
    check_pace(grid["pace"], killed_at)

    # The agent started by hand outlived the launcher's clean-up: what it and the killed one
    # left is cleaned up by hand (docs/distributed-run.md), the way the launcher does it.
    subprocess.run([wadc, "shm-clean", "--domain", domain], check=True)
    expect_nothing_left(run, shm_before)
    if lockstep == "strict":
        interrupt(wadc, scenario, work / "interrupted", domain)
    print("fault checks passed")


def deadline_variant(scenario, work):
    """The scenario with `launch.lockstep: deadline`, its paths made absolute."""
    text = absolute_paths(scenario).replace("launch: {mode: lockstep,", "launch: {mode: lockstep, lockstep: deadline,")
    if "lockstep: deadline" not in text:
        fail(f"{scenario}: no 'launch: {{mode: lockstep,' to add lockstep: deadline to")
    out = work / "agent_fault_deadline.yaml"
    out.write_text(text)
    return str(out)


def kill_and_restart(area_agent, scenario, run, work, domain):
    """SIGKILLs area_agent --area 3 past step KILL_AFTER_STEP and starts it again by hand."""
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
    return killed_at, restarted


def check_restarted(work, run):
    """The restarted agent joined a running run with the current policy and commanded to the
    end; returns the step it joined at."""
    joined = [line for line in (work / "restarted.log").read_text().splitlines() if "joined the run at step" in line]
    if not joined:
        fail("the restarted agent did not join a running run")
    join_step = int(joined[0].rsplit(" ", 1)[1])
    report = json.loads((run / "area-3.json").read_text())
    actuator = report["actuators"][0]
    if report["run_end"] != "horizon reached" or actuator["policy_version"] != 1:
        fail(f"restarted agent: {report['run_end']!r}, policy version {actuator['policy_version']}")
    if actuator["steps_commanded"] != 6000:
        fail(f"restarted agent commanded up to {actuator['steps_commanded']}")
    print(f"restarted area-3 joined at step {join_step} with policy version 1")
    return join_step


def check_strict(wadc, scenario, work, run, grid, killed_at, join_step):
    """The clock held for area-3 at its kill, the restart got the steps its channels hold
    again, nothing was dropped, and the run is the undisturbed one."""
    if grid["lockstep"] != "strict" or grid["deadline_misses"]:
        fail(f"{grid['lockstep']} lockstep, deadline misses {grid['deadline_misses'][:5]}")
    holds = [h for h in grid["clock_holds"] if "G14.dV" in h["waited_for"]]
    # The progress file counts in hundreds of steps: the kill was in the hundred after it.
    if not holds or not killed_at <= holds[0]["step"] < killed_at + 100:
        fail(f"no clock hold for G14.dV at the kill (step {killed_at}): {grid['clock_holds']}")
    print(f"clock held at step {holds[0]['step']} for {holds[0]['wall_s']:.2f} s")
    replays = [r for r in grid["replays"] if r["agent"] == "area-3"]
    if not replays or replays[0]["from_step"] != join_step or replays[0]["step"] != holds[0]["step"]:
        fail(f"grid_sim sent area-3 {grid['replays']}; it joined at {join_step}")
    summary = json.loads((run / "summary.json").read_text())
    if not summary["equivalent"]:
        fail("the summary says the strict run is not equivalent")
    subprocess.run([wadc, "simulate", scenario, "--out", str(work / "sim"), "--no-plot"], check=True,
                   stdout=subprocess.DEVNULL)
    expect_same_trajectory(work / "sim", run)


def check_deadline(run, grid, killed_at, join_step):
    """grid_sim gave G14.dV the fail-safe over one gap and took it back; area 3's readers
    saw its PMU streams miss their deadline."""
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
    if join_step <= killed_at:
        fail(f"restarted agent joined at {join_step}, before the kill at {killed_at}")
    # Its PMUs were silent for 3.5 s, past the links' 1 s deadline: the readers of area 3's
    # frames saw it (area 2 reads every area, area 4 its neighbour 3; area 1 and V1 do not
    # subscribe to area 3 at all, and saw a miss only when the run's 1 s stall crossed theirs).
    misses = {a: json.loads((run / f"{a}.json").read_text())["pmu_deadline_misses"] for a in ("area-2", "area-4")}
    if min(misses.values()) < 1:
        fail(f"no PMU deadline missed while area-3 was down: {misses}")
    print(f"PMU deadline misses seen while area-3 was down: {misses}")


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
