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
  - workers that leave in mid-training (one stopped, one killed) leave their requests to
    the others, one started in mid-training joins, and the training still ends with
    in-process training's K and curve;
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

from dds_test_support import absolute_paths, fail, served, shm_files

ITERATIONS, SAMPLES = 6, 20
LONG_ITERATIONS = 200  # long enough to lose two workers on the way


def short_scenario(source, work, name, iterations=ITERATIONS, **changes):
    """The source training scenario with absolute paths and fewer iterations."""
    text = absolute_paths(source)
    text = text.replace("iterations: 15000", f"iterations: {iterations}").replace("samples: 100", f"samples: {SAMPLES}")
    text = text.replace("runs: 16", "runs: 4").replace("checkpoint_every: 100", "checkpoint_every: 3")
    for old, new in changes.items():
        text = text.replace(old, new)
    path = work / name
    path.write_text(text)
    return path


def curve_without_time(run, iterations=ITERATIONS):
    with open(run / "curve.csv") as f:
        rows = list(csv.DictReader(f))
    if len(rows) != iterations:
        fail(f"{run}/curve.csv: {len(rows)} iterations, expected {iterations}")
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
        if served(log) == 0:
            fail(f"worker-{i} served no rollouts: {log[-2000:]}")
        print(f"worker-{i}: served {served(log)} rollouts")

    k_local = (work / "in_process" / "K.csv").read_text()
    k_dds = (work / "over_dds" / "K.csv").read_text()
    if k_local != k_dds:
        fail("K over DDS differs from K in-process")
    if curve_without_time(work / "in_process") != curve_without_time(work / "over_dds"):
        fail("curve.csv over DDS differs from in-process")
    print(f"K and the curve of {ITERATIONS} iterations (M = {SAMPLES}) equal in-process training")

    # A worker of another scenario (another Lambda) is refused by name of the file.
    other = short_scenario(source, work, "other.yaml", **{"lambda_max: 1.0e6": "lambda_max: 2.0e6"})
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

    leaving_workers(trainer, source, work, dds_opts)

    left = subprocess.run(["pgrep", "-f", f"worker .*{work}"], capture_output=True, text=True).stdout.split()
    if left:
        fail(f"processes left behind: {left}")
    if shm_files() - shm_before:
        fail(f"shared memory left behind: {sorted(shm_files() - shm_before)}")
    print("train workers checks passed")


def lose_two_workers(run, run_dir, workers, start_worker):
    """SIGTERM to worker-3 after iteration 3, SIGKILL to worker-2 after iteration 8, worker-4
    started after iteration 12; the trainer's log and the workers' logs once it ends."""
    def after_iteration(n):
        deadline = time.time() + 120
        while not (run_dir / "curve.csv").exists() or len((run_dir / "curve.csv").read_text().splitlines()) <= n:
            if time.time() > deadline or run.poll() is not None:
                fail(f"the training did not reach iteration {n}: {run.communicate()[0][-1000:]}")
            time.sleep(0.02)

    after_iteration(3)
    workers[2].send_signal(signal.SIGTERM)
    after_iteration(8)
    workers[1].kill()
    after_iteration(12)
    workers.append(start_worker(4))
    log = run.communicate(timeout=300)[0]
    return log, [w.communicate(timeout=60)[0] for w in workers]


def leaving_workers(trainer, source, work, dds_opts):
    """Workers that leave in mid-training, one stopped (SIGTERM: it says so) and one killed
    (SIGKILL: silent): their requests go to the worker left, and the training ends with the
    K and curve of in-process training."""
    long_run = short_scenario(source, work, "long.yaml", iterations=LONG_ITERATIONS)
    subprocess.run([trainer, str(long_run), "--out", str(work / "long_in_process")], check=True, capture_output=True)
    def start_worker(i):
        return subprocess.Popen([trainer, "worker", str(long_run), "--name", f"worker-{i}", *dds_opts],
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    workers = [start_worker(i) for i in (1, 2, 3)]
    run_dir = work / "long_over_dds"
    run = subprocess.Popen([trainer, str(long_run), "--out", str(run_dir), "--workers", "3", *dds_opts],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        log, worker_logs = lose_two_workers(run, run_dir, workers, start_worker)
    finally:
        for p in (run, *workers):
            if p.poll() is None:
                p.kill()
                p.wait()
    codes = [w.returncode for w in workers]
    if run.returncode != 0 or codes[0] != 0 or codes[2] != 0 or codes[3] != 0:
        fail(f"trainer exit {run.returncode}, workers {codes}: {log[-2000:]}")
    if "worker-3 left" not in log or "worker-2 went silent" not in log or "worker-4 joins" not in log:
        fail(f"the trainer did not report the workers that left and joined: {log[-2000:]}")
    if served(worker_logs[3]) == 0:
        fail(f"worker-4, started in mid-training, served nothing: {worker_logs[3][-1000:]}")
    if (work / "long_in_process/K.csv").read_text() != (run_dir / "K.csv").read_text():
        fail("K after workers left differs from in-process training")
    if curve_without_time(work / "long_in_process", LONG_ITERATIONS) != curve_without_time(run_dir, LONG_ITERATIONS):
        fail("curve.csv after workers left differs from in-process training")
    print(f"workers stopped and killed in mid-training, their requests went to the others; worker-4 "
          f"joined and served {served(worker_logs[3])}; K and the curve of {LONG_ITERATIONS} iterations "
          f"equal in-process training")
    # What the killed worker left in shared memory, removed as docs/distributed-run.md says.
    wadc = pathlib.Path(trainer).parent / "wadc"
    subprocess.run([str(wadc), "shm-clean", "--domain", dds_opts[dds_opts.index("--domain") + 1]],
                   check=True, capture_output=True)


if __name__ == "__main__":
    main()
