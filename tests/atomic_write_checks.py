#!/usr/bin/python3
"""A killed `wadc` leaves each result whole: the old file or the new one, never half of one.

Runs `wadc simulate` of a long scenario again and again into one folder, alternating two
horizons so that the old trajectory and a new one differ, and SIGKILLs it at random
moments: most of them while it writes (once its temporary file appears), the others
anywhere in the run. After each kill, trajectory.csv and summary.json are either exactly
what the folder held before that run or a complete new result (every row there, every
field a number, the summary's horizon that of the trajectory). Run by ctest.

Usage: atomic_write_checks.py WADC SCENARIO WORKDIR [KILLS] [SEED]
"""
import csv
import glob
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import time

RESULTS = ("trajectory.csv", "summary.json")


def fail(msg):
    sys.exit("FAIL: " + msg)


def write_scenario(source, horizon_s, path):
    """The source scenario with another horizon, its paths made absolute."""
    base = os.path.dirname(os.path.abspath(source))
    lines = []
    for line in open(source):
        key = line.split(":", 1)[0].strip()
        if key == "horizon_s":
            line = f"horizon_s: {horizon_s}\n"
        elif key in ("case", "gain") and not line.startswith(" "):
            value = line.split(":", 1)[1].split("#")[0].strip()
            line = f"{key}: {os.path.normpath(os.path.join(base, value))}\n"
        lines.append(line)
    with open(path, "w") as out:
        out.writelines(lines)


def snapshot(out):
    return {name: open(os.path.join(out, name), "rb").read()
            for name in RESULTS if os.path.exists(os.path.join(out, name))}


def trajectory_horizon(text, step_s):
    """The horizon of a whole trajectory.csv, or fail: every row there, every field a number."""
    if not text.endswith(b"\n"):
        fail("trajectory.csv does not end with a newline: torn")
    rows = list(csv.reader(text.decode().splitlines()))
    header, data = rows[0], rows[1:]
    for n, row in enumerate(data):
        if len(row) != len(header):
            fail(f"trajectory.csv row {n + 1} has {len(row)} fields, the header {len(header)}")
        try:
            [float(v) for v in row]
        except ValueError:
            fail(f"trajectory.csv row {n + 1} has a field that is no number")
    times = [float(row[0]) for row in data]
    if times[0] != 0.0 or len(data) != round(times[-1] / step_s) + 1:
        fail(f"trajectory.csv: {len(data)} rows from {times[0]} to {times[-1]} s: rows are missing")
    return times[-1]


def summary_horizon(text):
    """The horizon of a whole summary.json of a completed run, or fail."""
    try:
        summary = json.loads(text)
    except ValueError:
        fail("summary.json does not parse: torn")
    if not summary.get("completed"):
        fail(f"summary.json of a run that did not complete: {summary}")
    return summary["horizon_s"]


def check_complete(out, horizon_s, step_s):
    """The folder's results are one whole run of horizon_s."""
    now = snapshot(out)
    if set(now) != set(RESULTS):
        fail(f"results missing after a whole run: {sorted(now)}")
    if trajectory_horizon(now["trajectory.csv"], step_s) != horizon_s or \
            summary_horizon(now["summary.json"]) != horizon_s:
        fail(f"the results are not those of the run of {horizon_s} s")


def check_after_kill(out, before, horizons, step_s):
    """Each result is the one before the run or a whole new one: 'old', 'new' or, killed
    between the two writes (trajectory first), 'trajectory new'."""
    now = snapshot(out)
    changed = {name for name in RESULTS if now.get(name) != before.get(name)}
    if not changed:
        return "old"
    if any(name not in now for name in changed):
        fail(f"a result vanished: {sorted(changed - set(now))}")
    trajectory = trajectory_horizon(now["trajectory.csv"], step_s)
    if trajectory not in horizons:
        fail(f"trajectory.csv of a horizon no run had: {trajectory} s")
    if "summary.json" not in changed:
        return "trajectory new"
    if summary_horizon(now["summary.json"]) != trajectory:
        fail("the new summary.json is not that of the trajectory beside it")
    return "new"


def run(wadc, scenario, out):
    return subprocess.Popen([wadc, "simulate", scenario, "--out", out, "--no-plot"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def await_writing(p, out):
    """Returns once a temporary result file of this run appears (or the run ended)."""
    left = set(glob.glob(os.path.join(out, "*.tmp.*")))
    while p.poll() is None and not set(glob.glob(os.path.join(out, "*.tmp.*"))) - left:
        time.sleep(0.0005)


def writing_window(wadc, scenario, out):
    """How long a whole run takes from its first temporary file to its exit: the writes."""
    p = run(wadc, scenario, out)
    await_writing(p, out)
    started = time.monotonic()
    if p.wait() != 0:
        fail("an undisturbed run failed")
    return time.monotonic() - started


def kill_while_writing(p, out, rng, window_s):
    """SIGKILL a random moment into the writes (or just after them); whether a temporary
    file stood then, i.e. the kill cut a write short."""
    before = set(glob.glob(os.path.join(out, "*.tmp.*")))
    await_writing(p, out)
    time.sleep(rng.uniform(0.0, 1.2 * window_s))
    p.send_signal(signal.SIGKILL)
    p.wait()
    return bool(set(glob.glob(os.path.join(out, "*.tmp.*"))) - before)


def main():
    wadc, source, work = sys.argv[1:4]
    kills = int(sys.argv[4]) if len(sys.argv) > 4 else 12
    rng = random.Random(int(sys.argv[5]) if len(sys.argv) > 5 else 1)
    shutil.rmtree(work, ignore_errors=True)
    out = os.path.join(work, "run")
    os.makedirs(out)
    horizons = (30, 36)
    scenarios = []
    for h in horizons:
        scenarios.append(os.path.join(work, f"scenario-{h}.yaml"))
        write_scenario(source, h, scenarios[-1])
    step_s = 0.01

    started = time.monotonic()
    window_s = writing_window(wadc, scenarios[0], out)
    full_s = time.monotonic() - started
    check_complete(out, horizons[0], step_s)

    outcomes = {"old": 0, "new": 0, "trajectory new": 0}
    cut_writes = 0
    for k in range(kills):
        before = snapshot(out)
        p = run(wadc, scenarios[(k + 1) % 2], out)
        if k % 3 == 2:  # anywhere in the run
            time.sleep(rng.uniform(0.0, full_s))
            p.send_signal(signal.SIGKILL)
            p.wait()
        else:
            cut_writes += kill_while_writing(p, out, rng, window_s)
        outcomes[check_after_kill(out, before, horizons, step_s)] += 1
    if run(wadc, scenarios[1], out).wait() != 0:
        fail("the last, undisturbed run failed")
    check_complete(out, horizons[1], step_s)
    left = glob.glob(os.path.join(out, "*.tmp.*"))
    if cut_writes == 0:
        fail("no kill came while a result was being written: the test tested nothing")
    print(f"writes take {window_s:.2f} s of a {full_s:.2f} s run")
    print(f"{kills} kills, {cut_writes} of them in the middle of a write: {outcomes['old']} left the old results, {outcomes['new']} whole new "
          f"ones, {outcomes['trajectory new']} a whole new trajectory beside the old summary; "
          f"none a torn file ({len(left)} temporary files of killed writers left)")
    print("atomic write checks passed")


if __name__ == "__main__":
    main()
