#!/usr/bin/python3
"""SGDmax with its rollouts over DDS equals in-process training (tests/CMakeLists.txt:
train.workers_over_dds).

A short VSC-Risk training (the shipped scenario with few iterations and samples) runs twice
with the same seed: in one process, and as a trainer with 2 `trainer worker` processes that
answer its M rollouts of every iteration over DDS. Checks:
  - K.csv is the same to the last digit, and so is every number of curve.csv but the time;
  - both workers served rollouts (the M samples were spread) and exited 0 when the trainer
    finished;
  - a worker whose training scenario is not the trainer's fails with a clear error;
  - a worker stopped in mid-training makes the trainer stop at once, naming it;
  - nothing is left behind: no worker process, no Fast DDS shared-memory file.
Usage: train_workers_checks.py TRAINER SCENARIO WORK_DIR DOMAIN
"""
import csv
import pathlib
import shutil
import signal
import subprocess
import sys
import time

from dds_test_support import fail, shm_files

ITERATIONS, SAMPLES = 6, 20


def short_scenario(source, work, name, iterations=ITERATIONS, **changes):
    """The source training scenario with absolute paths and fewer iterations."""
    text = source.read_text().replace("../", f"{source.parent.parent}/")
    text = text.replace("iterations: 15000", f"iterations: {iterations}").replace("samples: 100", f"samples: {SAMPLES}")
    text = text.replace("runs: 50", "runs: 10").replace("checkpoint_every: 100", "checkpoint_every: 3")
    for old, new in changes.items():
        text = text.replace(old, new)
    path = work / name
    path.write_text(text)
    return path


def curve_without_time(run):
    with open(run / "curve.csv") as f:
        rows = list(csv.DictReader(f))
    if len(rows) != ITERATIONS:
        fail(f"{run}/curve.csv: {len(rows)} iterations, expected {ITERATIONS}")
    return [{k: v for k, v in r.items() if k != "seconds"} for r in rows]


def main():
    trainer, source, work, domain = sys.argv[1], pathlib.Path(sys.argv[2]).resolve(), pathlib.Path(sys.argv[3]), sys.argv[4]
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    shm_before = shm_files()
    scenario = short_scenario(source, work, "train.yaml")

    subprocess.run([trainer, str(scenario), "--out", str(work / "in_process")], check=True, capture_output=True)

    dds_opts = ["--domain", domain, "--startup-timeout", "60"]
    workers = [subprocess.Popen([trainer, "worker", str(scenario), "--name", f"worker-{i}", *dds_opts],
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
               for i in (1, 2)]
    run = subprocess.run([trainer, str(scenario), "--out", str(work / "over_dds"), "--workers", "2", *dds_opts],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=300)
    logs = [w.communicate(timeout=60)[0] for w in workers]
    if run.returncode != 0:
        fail(f"trainer over DDS exited {run.returncode}: {run.stdout[-2000:]}")
    for i, (w, log) in enumerate(zip(workers, logs), start=1):
        if w.returncode != 0:
            fail(f"worker-{i} exited {w.returncode}: {log[-2000:]}")
        served = [line for line in log.splitlines() if "served" in line]
        if not served or int(served[-1].split("served ")[1].split()[0]) == 0:
            fail(f"worker-{i} served no rollouts: {log[-2000:]}")
        print(served[-1].split("] ")[-1])

    k_local = (work / "in_process" / "K.csv").read_text()
    k_dds = (work / "over_dds" / "K.csv").read_text()
    if k_local != k_dds:
        fail("K over DDS differs from K in-process")
    if curve_without_time(work / "in_process") != curve_without_time(work / "over_dds"):
        fail("curve.csv over DDS differs from in-process")
    print(f"K and the curve of {ITERATIONS} iterations (M = {SAMPLES}) equal in-process training")

    # A worker of another scenario (other c) is refused by name of the file.
    other = short_scenario(source, work, "other.yaml", **{"c: 6.93e-7": "c: 5.0e-7"})
    bad = subprocess.Popen([trainer, "worker", str(other), "--name", "worker-x", *dds_opts],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    refused = subprocess.run([trainer, str(scenario), "--out", str(work / "refused"), "--workers", "1", *dds_opts],
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=120)
    bad_log = bad.communicate(timeout=60)[0]
    if bad.returncode != 2 or "is not the training scenario of the trainer" not in bad_log:
        fail(f"a worker of another scenario: exit {bad.returncode}, {bad_log[-1000:]}")
    if refused.returncode == 0 or "worker-x failed" not in refused.stdout:
        fail(f"the trainer did not report the refused worker: {refused.stdout[-1000:]}")
    print("a worker of another scenario fails by name; the trainer reports it")

    stopped_worker(trainer, source, work, dds_opts)

    left = subprocess.run(["pgrep", "-f", f"worker .*{work}"], capture_output=True, text=True).stdout.split()
    if left:
        fail(f"processes left behind: {left}")
    if shm_files() - shm_before:
        fail(f"shared memory left behind: {sorted(shm_files() - shm_before)}")
    print("train workers checks passed")


def stopped_worker(trainer, source, work, dds_opts):
    """A worker stopped (SIGTERM) in mid-training tells the trainer, which stops at once
    naming it, not after its 60 s result timeout."""
    long_run = short_scenario(source, work, "long.yaml", iterations=100000)
    workers = [subprocess.Popen([trainer, "worker", str(long_run), "--name", f"worker-{i}", *dds_opts],
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True) for i in (1, 2)]
    run_dir = work / "stopped"
    run = subprocess.Popen([trainer, str(long_run), "--out", str(run_dir), "--workers", "2", *dds_opts],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    deadline = time.time() + 120
    while not (run_dir / "curve.csv").exists() or len((run_dir / "curve.csv").read_text().splitlines()) < 3:
        if time.time() > deadline or run.poll() is not None:
            fail(f"the long training did not get going: {run.communicate()[0][-1000:]}")
        time.sleep(0.1)
    workers[1].send_signal(signal.SIGTERM)
    stopped_at = time.time()
    log = run.communicate(timeout=120)[0]
    took = time.time() - stopped_at
    for w in workers:
        w.communicate(timeout=60)
    if run.returncode == 0 or "worker-2 failed: stopped by a signal" not in log or took > 30:
        fail(f"trainer after worker-2 stopped: exit {run.returncode} after {took:.1f} s: {log[-1000:]}")
    print(f"a worker stopped mid-training: the trainer stopped {took:.1f} s later, naming it")


if __name__ == "__main__":
    main()
