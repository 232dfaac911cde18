#!/usr/bin/python3
"""A soak of the distributed run: agents and trainer workers killed at random (ctest: launch.soak).

ROUNDS launches, each lockstep (scenarios/launch/agent_fault.yaml, 6000 steps) or realtime
(scenarios/launch/realtime.yaml, 1000 steps) as the seeded draw says; in each, one or two
agents drawn from the case's (area and VSC agents; one in realtime) are SIGKILLed at random steps and
started again after their discovery lease (3.5 s), the way a supervisor would. Every round
must end with a result and a fault log:
  - `wadc launch` exits 0, grid_sim made every step, summary.json and a whole
    trajectory.csv (a row per step) are there; or the plant went unstable while agents
    were down (exit 3, grid_sim's failure says it lost synchronism, or that the integrator
    failed as the states diverged before the speed check saw it), a physical outcome the
    soak counts:
    in realtime a dead agent's nodes stay without feedback for the steps its restart takes;
    the results up to that step must then be whole;
  - the launch's summary names each killed agent's exit by SIGKILL;
  - lockstep is strict (the scenario's): a dead agent holds the clock until its restart,
    nothing is dropped, the summary says the run is equivalent, and its trajectory is the
    one of `wadc simulate` of the scenario, byte for byte: the same seed, the same result;
  - each restarted agent joined the running system and ended with the horizon, or, when
    the plant went unstable while it was down, found the run over and ended with it; one
    whose run was over by the time it would have been started again (unstable, or a late
    kill in a lockstep run that reached its horizon while the victim was down) is not, and
    the summary names it among the reports missing;
  - nothing is left behind (processes, shared memory, after shm-clean).
And a training round: SGDmax (scenarios/train/paper/vsc-risk.yaml, 40 iterations) with 3
trainer workers over DDS, of which one or two are SIGKILLed after random iterations and a
new one started each time; it must end with the K and curve of the undisturbed in-process
training of the same seed.
Prints the figures: kills tried and survived, runs completed, results lost (must be 0).
A longer soak: soak_checks.py BIN_DIR WORK_DIR DOMAIN 20 SEED.
Usage: soak_checks.py BIN_DIR WORK_DIR DOMAIN ROUNDS SEED
"""
import json
import pathlib
import random
import shutil
import signal
import subprocess
import sys
import time

from dds_test_support import expect_nothing_left, expect_same_trajectory, fail, shm_files
from fault_checks import progress, wait_for
from train_workers_checks import curve_without_time, short_scenario

ROOT = pathlib.Path(__file__).resolve().parent.parent
MODES = {"lockstep": (ROOT / "scenarios/launch/agent_fault.yaml", 6000),
         "realtime": (ROOT / "scenarios/launch/realtime.yaml", 1000)}
AGENTS = {**{f"area-{k}": ("area_agent", "--area", str(k)) for k in range(1, 6)},
          **{f"vsc-{v}": ("vsc_agent", "--vsc", v) for v in ("V1", "V2", "V3")}}
TRAINING = ROOT / "scenarios/train/paper/vsc-risk.yaml"
TRAINING_ITERATIONS = 40
LEASE_S = 3.5  # the dead participant's discovery lease (3 s) and a margin: see fault_checks.py


def pid_of(program, scenario, run, selector):
    found = subprocess.run(["pgrep", "-f", f"{program} {scenario} --run-dir {run} .*{' '.join(selector)}$"],
                           capture_output=True, text=True).stdout.split()
    return int(found[0]) if len(found) == 1 else None


def one_round(bin_dir, work, domain, mode, rng):
    scenario, steps = MODES[mode]
    run = work / "run"
    shm_before = shm_files()
    # Realtime keeps time: one victim, killed early enough to be back before the horizon.
    victims = rng.sample(sorted(AGENTS), rng.choice((1, 2)) if mode == "lockstep" else 1)
    kill_steps = sorted(rng.randrange(150, steps * (6 if mode == "lockstep" else 4) // 10) for _ in victims)
    launch = subprocess.Popen([str(bin_dir / "wadc"), "launch", str(scenario), "--out", str(run), "--domain", domain,
                               "--no-plot"], stdout=open(work / "launch.log", "w"), stderr=subprocess.STDOUT)
    restarted = []
    for victim, step in zip(victims, kill_steps):
        wait_for(lambda: progress(run) >= step or launch.poll() is not None, 120, f"step {step}")
        if (run / "grid_sim.json").exists():
            break  # the plant went unstable before this victim's step: the run is over
        program, flag, value = AGENTS[victim]
        pid = pid_of(program, scenario, run, (flag, value))
        if pid is None:
            fail(f"{mode}: no {victim} to kill at step {step}")
        subprocess.run(["kill", "-KILL", str(pid)], check=True)
        print(f"  {mode}: killed {victim} at step {progress(run)}")
        time.sleep(LEASE_S)
        log = work / f"restarted-{victim}.log"
        if (run / "grid_sim.json").exists():  # grid_sim's report: the run has ended
            restarted.append((victim, log, None))
            continue
        restarted.append((victim, log, subprocess.Popen(
            [str(bin_dir / program), str(scenario), "--run-dir", str(run), "--domain", domain, flag, value],
            stdout=open(log, "w"), stderr=subprocess.STDOUT)))
    code = launch.wait(timeout=900)
    for victim, _, p in restarted:
        if p is not None and p.wait(timeout=120) != 0:
            fail(f"{mode}: the restarted {victim} exited with {p.returncode}")
    grid = json.loads((run / "grid_sim.json").read_text())
    unstable = code == 3 and any(f in grid["failure"] for f in ("lost synchronism", "plant integration failed"))
    if code != 0 and not unstable:
        fail(f"{mode}: wadc launch exited with {code} (its log: {work / 'launch.log'})")
    results_lost = check_results(run, grid["steps"] if unstable else steps, unstable)
    summary = json.loads((run / "summary.json").read_text())
    for victim, log, p in restarted:
        if summary["exit_codes"].get(victim) != 128 + signal.SIGKILL:
            fail(f"{mode}: the summary has {victim} ending with {summary['exit_codes'].get(victim)}, not SIGKILL")
        if p is None:
            if victim not in summary["reports_missing"] or (run / f"{victim}.json").exists():
                fail(f"{mode}: {victim}, not started again, ended a run that {grid['failure']!r}; "
                     f"reports missing {summary['reports_missing']}")
            print(f"  {mode}: the run was over before {victim} would have been back; its report is missing")
            continue
        report = json.loads((run / f"{victim}.json").read_text())
        joined = "joined the run at step" in log.read_text()
        found_it_over = not joined and unstable and report["run_end"] == grid["failure"]
        if not found_it_over and ((report["run_end"] != "horizon reached" and not unstable) or not joined):
            fail(f"{mode}: restarted {victim}: joined {joined}, ended {report['run_end']!r}")
        if found_it_over:
            print(f"  {mode}: {victim}, started again, found the run over")
    victims = [victim for victim, _, _ in restarted]
    if unstable:
        print(f"  {mode}: the plant went unstable at step {grid['steps']} with {', '.join(victims)} "
              f"down or back: {grid['failure']}")
    if mode == "lockstep":
        if grid["deadline_misses"] or not summary["equivalent"]:
            fail(f"lockstep: {len(grid['deadline_misses'])} commands dropped, equivalent {summary['equivalent']}")
        expect_same_trajectory(undisturbed(bin_dir, work, scenario), run)
    subprocess.run([str(bin_dir / "wadc"), "shm-clean", "--domain", domain], check=True, capture_output=True)
    expect_nothing_left(run, shm_before)
    shutil.rmtree(run)
    return len(victims), results_lost, unstable


def undisturbed(bin_dir, work, scenario):
    """The run folder of `wadc simulate` of the scenario, made once per soak."""
    reference = work / f"simulate-{scenario.stem}"
    if not (reference / "trajectory.csv").exists():
        subprocess.run([str(bin_dir / "wadc"), "simulate", str(scenario), "--out", str(reference), "--no-plot"],
                       check=True, capture_output=True)
    return reference


def training_round(bin_dir, work, domain, rng):
    """Workers killed after random iterations: the K and curve of in-process training."""
    trainer = str(bin_dir / "trainer")
    scenario = short_scenario(TRAINING, work, "train.yaml", iterations=TRAINING_ITERATIONS)
    reference = work / "train_in_process"
    if not (reference / "K.csv").exists():
        subprocess.run([trainer, str(scenario), "--out", str(reference)], check=True, capture_output=True)
    shm_before = shm_files()
    dds = ["--domain", domain]
    names = iter(range(1, 100))

    def start_worker():
        name = f"worker-{next(names)}"
        return name, subprocess.Popen([trainer, "worker", str(scenario), "--name", name, *dds],
                                      stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    workers = [start_worker() for _ in range(3)]
    run_dir = work / "train_over_dds"
    shutil.rmtree(run_dir, ignore_errors=True)
    run = subprocess.Popen([trainer, str(scenario), "--out", str(run_dir), "--workers", "3", *dds],
                           stdout=open(work / "train.log", "w"), stderr=subprocess.STDOUT)
    kills = sorted(rng.sample(range(3, TRAINING_ITERATIONS - 5), rng.choice((1, 2))))
    try:
        for iteration in kills:
            wait_for(lambda: run.poll() is not None or ((run_dir / "curve.csv").exists() and
                     len((run_dir / "curve.csv").read_text().splitlines()) > iteration), 300, f"iteration {iteration}")
            alive = [(n, w) for n, w in workers if w.poll() is None]
            name, victim = rng.choice(alive)
            victim.kill()
            victim.wait()
            workers.append(start_worker())
            print(f"  training: killed {name} after iteration {iteration}, started {workers[-1][0]}")
        code = run.wait(timeout=600)
    finally:
        for _, w in workers:
            if w.poll() is None:
                w.terminate()
                w.wait(timeout=30)
    if code != 0:
        fail(f"training: the trainer exited with {code} (its log: {work / 'train.log'})")
    if (reference / "K.csv").read_text() != (run_dir / "K.csv").read_text():
        fail("training: K with workers killed differs from the in-process K")
    if curve_without_time(reference, TRAINING_ITERATIONS) != curve_without_time(run_dir, TRAINING_ITERATIONS):
        fail("training: the curve with workers killed differs from in-process training")
    subprocess.run([str(bin_dir / "wadc"), "shm-clean", "--domain", domain], check=True, capture_output=True)
    if shm_files() - shm_before:
        fail(f"training: shared memory left behind: {sorted(shm_files() - shm_before)}")
    return len(kills), 0, False


def check_results(run, steps, ended_early):
    """The run's results are whole: summary.json parses, trajectory.csv has every step made
    (all of them, unless the plant went unstable); 1 when they are not, else 0."""
    try:
        json.loads((run / "summary.json").read_text())
        rows = (run / "trajectory.csv").read_text().splitlines()
        grid = json.loads((run / "grid_sim.json").read_text())
    except (OSError, ValueError) as e:
        print(f"  a result is lost: {e}")
        return 1
    if len(rows) != steps + 2 or not all(rows):  # the header, steps 0..steps
        print(f"  {run}/trajectory.csv: {len(rows)} lines for {steps} steps")
        return 1
    if grid["steps"] != steps or (bool(grid["failure"]) != ended_early):
        fail(f"{run}: {grid['steps']} of {steps} steps, {grid['failure']!r}")
    return 0


def main():
    bin_dir, work, domain = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2]), sys.argv[3]
    rounds, seed = int(sys.argv[4]), int(sys.argv[5])
    rng = random.Random(seed)
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    kills = runs = lost = unstable_runs = 0
    for r in range(rounds):
        mode = "training" if r == 0 else rng.choice(sorted(MODES))  # the first round trains
        print(f"round {r + 1} of {rounds}: {mode}")
        if mode == "training":
            killed, results_lost, unstable = training_round(bin_dir, work, domain, rng)
        else:
            killed, results_lost, unstable = one_round(bin_dir, work, domain, mode, rng)
        kills += killed
        runs += 1
        lost += results_lost
        unstable_runs += unstable
    print(f"soak: {kills} kills survived of {kills} tried, {runs} runs of {rounds} completed ({unstable_runs} of them "
          f"ended by the plant going unstable), {lost} results lost")
    if lost:
        fail(f"{lost} results lost")
    print("soak checks passed")


if __name__ == "__main__":
    main()
