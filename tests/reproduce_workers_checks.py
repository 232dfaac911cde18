#!/usr/bin/python3
"""`wadc reproduce --workers 2` (the sweeps' runs on scenario workers over DDS) gives the sweep
tables of the in-process run (tests/CMakeLists.txt: reproduce.workers_equal_in_process,
reproduce.worker_killed_mid_sweep).

The small reproduce of reproduce.small (2 scenarios per set, no DDS stage; no report, which
only reads the tables) runs in-process once (`baseline`: the tests' fixture) and with 2
workers in each test. Checks:
  - every results/<study>.csv equals the in-process one byte for byte but for the last column,
    wall_s: the run's measured wall time, which differs between any two runs, in-process too;
  - both workers served runs, and ended 0 when the sweep finished;
  - with `kill`: one worker SIGKILLed once it has served some runs; its runs under way go to
    the other, and the tables are still complete and equal;
  - nothing is left behind: no worker process, no Fast DDS shared-memory file.
usage: reproduce_workers_checks.py WADC BASELINE_DIR baseline
       reproduce_workers_checks.py WADC BASELINE_DIR OUT_DIR DOMAIN [kill]
"""
import os
import pathlib
import shutil
import signal
import subprocess
import sys
import time

from dds_test_support import fail, shm_files

SMALL = ["--profile", "quick", "--scenarios", "2", "--no-dds", "--no-report"]


def tables(out):
    """Each study's table without the wall_s column."""
    found = {}
    for csv in sorted((out / "results").glob("*.csv")):
        found[csv.name] = "\n".join(line.rsplit(",", 1)[0] for line in csv.read_text().splitlines())
    if len(found) != 5:
        fail(f"{out}/results: {sorted(found)}, expected the 5 studies")
    return found


def runs_served(log):
    return sum(1 for line in log.splitlines() if ": run " in line)


def worker_pid(out, name):
    found = subprocess.run(["pgrep", "-f", "--", f"scenario_worker --name {name} .*{out}"],
                           capture_output=True, text=True).stdout.split()
    if len(found) != 1:
        fail(f"expected one process of {name}, found {found}")
    return int(found[0])


def kill_after_some_runs(run, out, name="worker-1", runs=5):
    """SIGKILL to `name` once its log shows `runs` runs served: it dies with runs under way."""
    log = out / "workers" / f"{name}.log"
    deadline = time.time() + 120
    while not log.exists() or runs_served(log.read_text()) < runs:
        if time.time() > deadline or run.poll() is not None:
            fail(f"{name} did not serve {runs} runs: {run.communicate()[0][-2000:]}")
        time.sleep(0.02)
    os.kill(worker_pid(out, name), signal.SIGKILL)
    return runs_served(log.read_text())


def baseline(wadc, out):
    shutil.rmtree(out, ignore_errors=True)
    subprocess.run([wadc, "reproduce", *SMALL, "--out", str(out)], check=True, capture_output=True)
    tables(out)
    print("reproduce workers checks passed (the in-process baseline)")


def main():
    wadc, in_process = sys.argv[1], pathlib.Path(sys.argv[2])
    if sys.argv[3] == "baseline":
        return baseline(wadc, in_process)
    work, domain = pathlib.Path(sys.argv[3]), sys.argv[4]
    kill = len(sys.argv) > 5 and sys.argv[5] == "kill"
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    shm_before = shm_files()
    over_dds = work / "workers"
    t0 = time.time()
    run = subprocess.Popen([wadc, "reproduce", *SMALL, "--out", str(over_dds), "--workers", "2", "--domain", domain],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        killed_after = kill_after_some_runs(run, over_dds) if kill else 0
        log = run.communicate(timeout=300)[0]
    finally:
        if run.poll() is None:
            run.kill()
            run.wait()
    if run.returncode != 0:
        fail(f"reproduce --workers 2 exited {run.returncode}: {log[-3000:]}")
    print(f"reproduce --workers 2: {time.time() - t0:.1f} s")
    logs = {n: (over_dds / "workers" / f"{n}.log").read_text() for n in ("worker-1", "worker-2")}
    for name, text in logs.items():
        if runs_served(text) == 0:
            fail(f"{name} served no runs: {text[-1000:]}")
        if not (kill and name == "worker-1") and f"{name}: served" not in text:
            fail(f"{name} did not end when the sweep finished: {text[-1000:]}")
        print(f"{name}: served {runs_served(text)} runs")
    if kill:
        if "worker-1 went silent" not in log and "worker-1 left" not in log:
            fail(f"the sweep did not report the killed worker: {log[-3000:]}")
        print(f"worker-1 killed after {killed_after} runs; its runs under way went to worker-2")
    ours, theirs = tables(in_process), tables(over_dds)
    for name in ours:
        if ours[name] != theirs[name]:
            fail(f"results/{name} over DDS differs from in-process")
    print(f"the 5 sweep tables ({sum(t.count(chr(10)) for t in ours.values())} runs) equal in-process")
    left = subprocess.run(["pgrep", "-f", "--", f"scenario_worker .*{work}"], capture_output=True, text=True).stdout.split()
    if left:
        fail(f"processes left behind: {left}")
    if shm_files() - shm_before:
        fail(f"shared memory left behind: {sorted(shm_files() - shm_before)}")
    shutil.rmtree(work, ignore_errors=True)
    print("reproduce workers checks passed")


if __name__ == "__main__":
    main()
