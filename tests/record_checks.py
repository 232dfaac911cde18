"""Record and replay (docs/record-replay.md): a short lockstep launch with launch.record, its
recording replayed in lockstep to fresh agents on another domain, whose commands must equal
the recorded ones bit for bit; its export (one CSV per topic, fields decoded); and bad
recordings refused with an error naming the file and what is expected; a paced replay of the
measurements and PMU frames recorded again, byte for byte the same.

usage: record_checks.py WADC SCENARIO OUT RECORD_DOMAIN REPLAY_DOMAIN"""
import csv
import json
import os
import pathlib
import re
import shutil
import sqlite3
import subprocess
import sys
import time

from dds_test_support import fail

wadc, scenario, out, record_domain, replay_domain = sys.argv[1:6]
out = pathlib.Path(out).resolve()
bin_dir = pathlib.Path(wadc).resolve().parent
shutil.rmtree(out, ignore_errors=True)
out.mkdir(parents=True)

run = out / "run"
launch = subprocess.run([wadc, "launch", scenario, "--out", str(run), "--domain", record_domain],
                        capture_output=True, text=True, timeout=120)
if launch.returncode != 0:
    fail(f"launch: {launch.returncode}: {launch.stderr[-2000:]}")
recording = run / "record.db3"
db = sqlite3.connect(recording)
counts = dict(db.execute("SELECT t.name, count(m.id) FROM topics t LEFT JOIN messages m "
                         "ON m.topic_id = t.id GROUP BY t.name"))
steps = json.loads((run / "grid_sim.json").read_text())["steps"]
if counts.get("wadc/plant/measurement") != steps:
    fail(f"{counts.get('wadc/plant/measurement')} measurements recorded of {steps} steps")
agents = sorted(n.rsplit("/", 1)[1] for n in counts if n.startswith("wadc/control/command/"))
if len(agents) != 8 or not any(n.startswith("wadc/wams/pmu/area-") for n in counts):
    fail(f"recorded topics: {sorted(counts)}")
db.close()

# Replay to fresh agents: the agents' own processes, grid_sim's place taken by the replay.
replay_dir = out / "replay"
replay_dir.mkdir()
agent_processes = []
for agent in agents:
    kind, which = agent.split("-", 1)
    program, option = ("area_agent", "--area") if kind == "area" else ("vsc_agent", "--vsc")
    agent_processes.append(subprocess.Popen(
        [str(bin_dir / program), scenario, "--run-dir", str(replay_dir), "--domain", replay_domain,
         option, which], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
report = out / "replay.json"
replay = subprocess.run([wadc, "replay", str(recording), "--domain", replay_domain, "--lockstep",
                         "--report", str(report)], capture_output=True, text=True, timeout=120)
for p in agent_processes:
    p.wait(timeout=30)
if replay.returncode != 0:
    fail(f"replay: {replay.returncode}: {(replay.stdout + replay.stderr)[-2000:]}")
compared = json.loads(report.read_text())
if compared["differ"] or compared["missing"] or compared["equal"] != compared["recorded_commands"]:
    fail(f"replayed commands differ from the recorded: {compared}")
if compared["equal"] < 8 * (steps - 1):
    fail(f"only {compared['equal']} commands compared over {steps} steps")
print(f"replay: {compared['equal']} commands equal the recorded bit for bit")

# Replayed at the recorded pace with the PMU frames and no agent, and recorded again:
# the measurements and frames go out byte for byte as they were recorded.
again = out / "again.db3"
recorder = subprocess.Popen([wadc, "record", "--domain", replay_domain, "--out", str(again),
                             "--duration", "5"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
time.sleep(0.5)
subprocess.run([wadc, "replay", str(recording), "--domain", replay_domain, "--pmu", "--no-agents",
                "--rate", "1", "--startup-timeout", "10"], capture_output=True, timeout=60, check=True)
recorder.wait(timeout=30)


def payloads(path, topic):
    with sqlite3.connect(path) as c:
        return [r[0] for r in c.execute("SELECT data FROM messages m JOIN topics t ON t.id = m.topic_id "
                                        "WHERE t.name = ? ORDER BY m.id", (topic,))]


for name in [n for n in counts if n == "wadc/plant/measurement" or n.startswith("wadc/wams/pmu/")]:
    if payloads(again, name) != payloads(recording, name):
        fail(f"{name}: the replayed payloads are not the recorded ones")

# Export: one CSV per recorded topic with a sample per row; the measurements' steps are the
# run's, each at step * step_s.
csv_dir = out / "csv"
export = subprocess.run([wadc, "export", str(recording), "--out", str(csv_dir)],
                        capture_output=True, text=True, timeout=60)
if export.returncode != 0:
    fail(f"export: {export.stderr}")
for name, n in counts.items():
    path = csv_dir / (name.replace("/", "_") + ".csv")
    rows = list(csv.DictReader(path.open())) if n else []
    if len(rows) != n:
        fail(f"{path}: {len(rows)} rows, {n} recorded")
measurements = list(csv.DictReader((csv_dir / "wadc_plant_measurement.csv").open()))
if [int(r["step"]) for r in measurements] != list(range(steps)):
    fail("the exported measurements are not steps 0, 1, ...")
if any(abs(float(r["time_s"]) - 0.01 * int(r["step"])) > 1e-9 for r in measurements):
    fail("an exported measurement's time_s is not step * step_s")
if len(measurements[0]["wadc_state"].split()) != 4 * 16:
    fail("an exported measurement does not carry 4 states per SG of the 16")

# Bad recordings: not SQLite, truncated, a type that is no wire type.
not_db = out / "not.db3"
not_db.write_text("case: ieee68\n" * 200)
truncated = out / "truncated.db3"
truncated.write_bytes(recording.read_bytes()[: recording.stat().st_size // 3])
unknown = out / "unknown.db3"
shutil.copy(recording, unknown)
with sqlite3.connect(unknown) as c:
    c.execute("UPDATE topics SET type = 'geometry_msgs::msg::Twist' WHERE name = 'wadc/sim/clock'")
expectations = {not_db: "file is not a database", truncated: "expected a wadc recording",
                unknown: "has type 'geometry_msgs::msg::Twist', which is no wadc wire type"}
for bad, expected in expectations.items():
    for command in (["export", str(bad), "--out", str(out / "bad")],
                    ["replay", str(bad), "--domain", replay_domain]):
        r = subprocess.run([wadc] + command, capture_output=True, text=True, timeout=30)
        message = r.stdout + r.stderr
        if r.returncode == 0 or str(bad) not in message or expected not in message:
            fail(f"{' '.join(command[:2])}: {r.returncode}, expected '{expected}': {message[-500:]}")

# Nothing left of this test's domains: other tests' DDS processes may run meanwhile (their
# own domains), so only the shared-memory ports of these two are checked (Fast DDS's ports
# of domain d lie in [7400 + 250 d, 7650 + 250 d)).
domains = (int(record_domain), int(replay_domain))
left = [f for f in os.listdir("/dev/shm") if (m := re.fullmatch(r"fastrtps_port(\d+)", f))
        and any(7400 + 250 * d <= int(m.group(1)) < 7650 + 250 * d for d in domains)]
if left:
    fail(f"shared memory of domains {domains} left behind: {left}")
print("record checks passed")
