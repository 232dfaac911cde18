#!/usr/bin/python3
"""wadc launch with a train section (tests/CMakeLists.txt: launch.train).

A short VSC-Risk training (4 s windows, M = 10, 4 iterations) launched from a scenario whose
train section asks for 2 statistics rollouts over DDS and 2 trainer workers. Checks:
  - each statistics rollout ran the linear plant over DDS (9 processes, lockstep) and its
    trajectory is `wadc simulate`'s of the same generated scenario to 1e-9: the statistics
    of xi' come from the links' delays as the in-process channel model applies them;
  - the trainer trained with those statistics (its statistics/ equals statistics-over-dds/)
    for the iterations asked, its rollouts answered by both workers;
  - the run after it used the trained gain and completed; nothing is left behind.
Usage: train_launch_checks.py WADC SOURCE_DIR WORK_DIR DOMAIN
"""
import csv
import pathlib
import shutil
import subprocess
import sys

from dds_test_support import absolute_paths, expect_nothing_left, fail, served, shm_files


def write_scenarios(root, work):
    # From the shipped VSC gain, which holds the 6th-order plant through 0.1 s links: the
    # test is of the distributed pipeline, not of a design.
    train = absolute_paths(root / "scenarios/train/paper/vsc-risk.yaml").replace(
        "gains/lqr-structured-vsc.csv", "gains/vsc.csv")
    for old, new in {"window_s: 20": "window_s: 4", "samples: 100": "samples: 10"}.items():
        train = train.replace(old, new)
    (work / "train.yaml").write_text(train)
    (work / "launch.yaml").write_text(f"""case: {root}/scenarios/cases/ieee68.yaml
plant: {{model: 6th, exciters: paper}}
horizon_s: 6
seed: 1
gain: {root}/scenarios/gains/vsc-risk.csv
channel: {{qos: {root}/scenarios/qos/wams-h100ms-loss5.xml}}
launch: {{mode: lockstep, command_deadline_s: 2.0}}
train: {{scenario: {work}/train.yaml, statistics_runs: 2, iterations: 4, workers: 2}}
disturbances:
  - {{type: fault, bus: 29, start_s: 0.1, clear_s: 0.15, reactance_pu: 0.0001}}
""")
    return work / "launch.yaml"


def rows(path):
    with open(path) as f:
        return list(csv.reader(f))


def max_state_difference(a, b):
    ra, rb = rows(a), rows(b)
    if ra[0] != rb[0] or len(ra) != len(rb):
        fail(f"{a} and {b} differ in shape")
    cols = [i for i, name in enumerate(ra[0]) if ".x." in name]
    return max(abs(float(x[i]) - float(y[i])) for x, y in zip(ra[1:], rb[1:]) for i in cols)


def main():
    wadc, root, work, domain = sys.argv[1], pathlib.Path(sys.argv[2]), pathlib.Path(sys.argv[3]), sys.argv[4]
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    shm_before = shm_files()
    run = work / "run"
    out = subprocess.run([wadc, "launch", str(write_scenarios(root, work)), "--out", str(run), "--domain", domain,
                          "--no-plot"], capture_output=True, text=True, timeout=600)
    if out.returncode != 0:
        fail(f"wadc launch exited {out.returncode}: {out.stdout[-2000:]} {out.stderr[-2000:]}")
    train = run / "train"
    for n in (0, 1):
        rollout = train / f"rollout-{n}"
        if "model: linear" not in (train / f"rollout-{n}.yaml").read_text():
            fail(f"rollout {n} did not ask for the linear plant")
        sim = work / f"simulate-{n}"
        subprocess.run([wadc, "simulate", str(train / f"rollout-{n}.yaml"), "--out", str(sim), "--no-plot"],
                       check=True, capture_output=True)
        diff = max_state_difference(rollout / "trajectory.csv", sim / "trajectory.csv")
        if diff > 1e-9:
            fail(f"rollout {n} over DDS differs from wadc simulate by {diff}")
        print(f"statistics rollout {n}: DDS trajectory = in-process (max state difference {diff:.1e})")
    for name in ("mean.csv", "W.csv", "M3.csv", "m4.csv"):
        used = [[float(v) for v in r] for r in rows(train / "statistics" / name)]
        measured = [[float(v) for v in r] for r in rows(train / "statistics-over-dds" / name)]
        if used != measured:
            fail(f"the trainer's statistics/{name} is not the one measured over DDS")
    curve = rows(train / "curve.csv")
    if len(curve) - 1 != 4:
        fail(f"{len(curve) - 1} iterations trained, 4 asked")
    for w in (1, 2):
        log = (train / "logs" / f"worker-{w}.log").read_text()
        if served(log) == 0:
            fail(f"worker-{w} served no rollouts: {log[-1000:]}")
    evaluation = (run / "evaluation.yaml").read_text()
    if f"gain: {train}/K.csv" not in evaluation:
        fail(f"the run after training did not use the trained gain:\n{evaluation}")
    if not (run / "trajectory.csv").exists() or "wrote" not in out.stdout:
        fail("the run after training wrote no results")
    print("trained with the statistics over DDS by 2 workers; the run used the trained gain")
    expect_nothing_left(run, shm_before)
    left = subprocess.run(["pgrep", "-f", f"worker {work}"], capture_output=True, text=True).stdout.split()
    if left:
        fail(f"workers left behind: {left}")
    print("train launch checks passed")


if __name__ == "__main__":
    main()
