"""What the DDS test scripts share: failing with a message, reading a completed run and a
worker's log, and checking that a run left no process and no Fast DDS shared-memory file behind."""
import json
import os
import re
import subprocess
import sys


def fail(message):
    print("FAIL:", message)
    sys.exit(1)


def completed_run(run_dir, steps):
    """grid_sim.json of a run that must have made all its `steps` steps without a failure."""
    grid = json.loads((run_dir / "grid_sim.json").read_text())
    if grid["steps"] != steps or grid["failure"]:
        fail(f"{run_dir}: {grid['steps']} of {steps} steps, {grid['failure']!r}")
    return grid


def served(log):
    """The rollouts a trainer worker's log says it served (0 without the line)."""
    lines = [line for line in log.splitlines() if "served" in line]
    return int(lines[-1].split("served ")[1].split()[0]) if lines else 0


def expect_same_trajectory(expected_dir, run_dir):
    """The two runs' trajectory.csv are the same text: equal to the last digit."""
    expected = (expected_dir / "trajectory.csv").read_text().splitlines()
    got = (run_dir / "trajectory.csv").read_text().splitlines()
    for row, (a, b) in enumerate(zip(expected, got)):
        if a != b:
            fail(f"{run_dir}/trajectory.csv differs from {expected_dir}'s at line {row + 1}")
    if len(expected) != len(got):
        fail(f"{run_dir}/trajectory.csv: {len(got)} lines, {expected_dir}'s {len(expected)}")
    print(f"{run_dir}/trajectory.csv equals {expected_dir}'s ({len(got)} lines)")


def shm_files():
    return {f for f in os.listdir("/dev/shm") if f.startswith(("fastrtps_", "fast_datasharing_", "sem.fastrtps_"))}


def expect_nothing_left(run_dir, shm_before):
    # "--": the pattern starts with a dash, which pgrep would take for an option.
    found = subprocess.run(["pgrep", "-f", "--", f"--run-dir {run_dir}"], capture_output=True, text=True)
    if found.returncode not in (0, 1):
        fail(f"pgrep failed: {found.stderr}")
    left = found.stdout.split()
    if left:
        fail(f"processes left behind: {left}")
    new_shm = shm_files() - shm_before
    if new_shm:
        fail(f"shared memory left behind: {sorted(new_shm)}")


def absolute_paths(source):
    """The text of a scenario file with its relative paths (../...) made absolute."""
    return re.sub(r"(\.\./[^\s,}]+)", lambda m: str((source.parent / m.group(1)).resolve()),
                  source.read_text())
