#!/usr/bin/python3
"""SGDmax iterations with the rollouts in-process against over DDS (issue 4's trainer).

The shipped VSC-Risk training (M = 100 rollouts of 20 s per iteration) for ITERATIONS
iterations: in one process on all cores, and as a trainer with 1 and 2 `trainer worker`
processes on this machine. Prints the median seconds per iteration (curve.csv) of each and
the ratio to in-process, and checks that the K of every variant is the same.
Usage: bench/train_workers_bench.py TRAINER WORK_DIR [ITERATIONS]
"""
import csv
import pathlib
import shutil
import statistics
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))
from dds_test_support import absolute_paths  # noqa: E402

SOURCE = ROOT / "scenarios/train/paper/vsc-risk.yaml"


def scenario(work, iterations):
    text = absolute_paths(SOURCE).replace("iterations: 15000", f"iterations: {iterations}")
    path = work / "train.yaml"
    path.write_text(text)
    return path


def seconds_per_iteration(run):
    with open(run / "curve.csv") as f:
        return statistics.median(float(r["seconds"]) for r in csv.DictReader(f))


def main():
    trainer, work = sys.argv[1], pathlib.Path(sys.argv[2])
    iterations = int(sys.argv[3]) if len(sys.argv) > 3 else 20
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    s = scenario(work, iterations)
    subprocess.run([trainer, str(s), "--out", str(work / "in_process")], check=True, capture_output=True)
    base = seconds_per_iteration(work / "in_process")
    print(f"in-process (all cores): {1e3 * base:.1f} ms per iteration (median of {iterations})")
    for workers in (1, 2):
        opts = ["--domain", "48"]
        procs = [subprocess.Popen([trainer, "worker", str(s), "--name", f"worker-{i}", *opts],
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
                 for i in range(1, workers + 1)]
        run = work / f"workers_{workers}"
        subprocess.run([trainer, str(s), "--out", str(run), "--workers", str(workers), *opts],
                       check=True, capture_output=True)
        for p in procs:
            p.wait(timeout=60)
        t = seconds_per_iteration(run)
        same = (run / "K.csv").read_text() == (work / "in_process" / "K.csv").read_text()
        print(f"{workers} worker(s) over DDS: {1e3 * t:.1f} ms per iteration, {t / base:.2f}x in-process; "
              f"K {'equal' if same else 'DIFFERENT'}")


if __name__ == "__main__":
    main()
