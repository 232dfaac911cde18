#!/usr/bin/python3
"""A lockstep launch's PMU streams decoded by a real C37.118 decoder (tests/CMakeLists.txt:
launch.c37118).

Runs `wadc launch` of scenarios/launch/c37118.yaml (the gateway serves a float and an int16
stream), connects one client per stream on the loopback that asks for CFG-1, CFG-3, the header,
CFG-2 and then data, records every byte both ways into a pcap file (written here, raw IPv4
with TCP segments, no capture privilege needed), and decodes the file with
`tshark -d tcp.port==PORT,synphasor`. Checks:
  - no malformed frame, every frame's checksum good, the frame types asked for all present;
  - every data frame's FREQ, phasor angle and time stamp equal the run's trajectory.csv at
    that time within the format's resolution (float32; 1 mHz, 1e-4 rad and the magnitude's
    scale for int16);
  - on another connection, a frame with a bad CHK, a flood of commands and a truncated frame
    are refused and counted by the gateway (pmu_gateway.json);
  - with CLIENT_DOMAIN and RECORDER: `pmu_gateway --connect` reads the float stream and
    publishes it as PMU frames on CLIENT_DOMAIN, where RECORDER (tests/pmu_frame_recorder.cpp)
    records them: every sample's delta, omega, Efd and bus frequency equal the trajectory's
    within float32's resolution (the round trip).
Exits 77 (ctest: skipped) when tshark is not installed.
Usage: c37118_checks.py WADC SCENARIO WORK_DIR DOMAIN [CLIENT_DOMAIN RECORDER]
"""
import cmath
import csv
import datetime
import fcntl
import os
import json
import math
import pathlib
import re
import shutil
import socket
import struct
import subprocess
import sys
import threading
import time

from dds_test_support import expect_nothing_left, fail, shm_files

PORTS = {47120: ("float", 1), 47121: ("int16", 2)}
CLIENT_PORT = {47120: 50120, 47121: 50121}
VOLTAGE_BASE_V = 345e3 / math.sqrt(3)


def crc_ccitt(data):
    crc = 0xFFFF
    for byte in data:
        crc ^= byte << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1021) if crc & 0x8000 else crc << 1
            crc &= 0xFFFF
    return crc


def command(idcode, cmd):
    """A C37.118.2-2011 command frame, built from the standard's layout."""
    body = struct.pack(">BBHHIIH", 0xAA, 0x42, 18, idcode, 0, 0, cmd)
    return body + struct.pack(">H", crc_ccitt(body))


class Recorder:
    """The bytes of one TCP connection, both ways, as segments for the pcap."""

    def __init__(self, server_port):
        self.server_port = server_port
        self.segments = []  # (time, from_client, bytes)

    def add(self, from_client, data):
        self.segments.append((time.time(), from_client, data))


def live_shm():
    """Fast DDS files whose "_el" lock a live process holds, with their segment and mutex:
    another run's on this machine once this run's processes are gone (cli/shared_memory.cpp
    tells a stale file the same way)."""
    live = set()
    for lock in (f for f in shm_files() if f.endswith("_el")):
        try:
            fd = os.open(os.path.join("/dev/shm", lock), os.O_RDONLY)
        except OSError:
            continue
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            owner = lock[:-3]
            live |= {lock, owner, "sem." + owner + "_mutex"}
        finally:
            os.close(fd)
    return live


def connect(port, deadline_s):
    until = time.time() + deadline_s
    while True:
        try:
            return socket.create_connection(("127.0.0.1", port), timeout=1)
        except OSError:
            if time.time() > until:
                raise
            time.sleep(0.01)


def client(port, recorder, errors):
    """Asks for CFG-1, CFG-3, the header and CFG-2, turns data on, reads to the end."""
    try:
        s = connect(port, 30)
        s.settimeout(20)
        idcode = PORTS[port][1]
        for cmd in (4, 6, 3, 5, 2):  # CFG-1, CFG-3, header, CFG-2, data on
            frame = command(idcode, cmd)
            s.sendall(frame)
            recorder.add(True, frame)
            time.sleep(0.02)
        while True:
            data = s.recv(65536)
            if not data:
                break
            recorder.add(False, data)
        s.close()
    except Exception as e:  # reported by the main thread
        errors.append(f"client of port {port}: {e!r}")


FLOOD = 60  # commands at once: beyond the gateway's 20 a second (bursts of 20)


def send_bad_input(port):
    """On a connection of its own (not in the capture): a command with a wrong CHK, a flood
    of CFG-2 requests, and half a command cut off by the end of the connection."""
    s = connect(port, 30)
    good = command(PORTS[port][1], 5)
    bad = bytearray(good)
    bad[-1] ^= 0xFF
    s.sendall(bytes(bad) + good * FLOOD + good[:9])
    time.sleep(0.2)
    s.close()


def check_refusals(gateway):
    """What send_bad_input sent, as the gateway counted it (pmu_gateway.json)."""
    stream = gateway["streams"][0]
    refused = stream["frames_refused"]
    print(f"port {stream['port']}: refused {refused}, {stream['commands_ignored']} of "
          f"{stream['commands']} commands ignored")
    if refused["bad_crc"] != 1 or refused["truncated"] != 1 or sum(refused.values()) != 2:
        fail(f"the gateway counted {refused} for one frame with a bad CHK and one cut off")
    # 20 answered at once, a few more as the bucket refills while it reads.
    if not FLOOD - 25 <= stream["commands_ignored"] <= FLOOD - 20:
        fail(f"{stream['commands_ignored']} of a flood of {FLOOD} commands ignored")


def ip_tcp(src_port, dst_port, seq, ack, flags, payload):
    tcp = struct.pack(">HHIIBBHHH", src_port, dst_port, seq, ack, 5 << 4, flags, 65535, 0, 0)
    total = 20 + len(tcp) + len(payload)
    ip = struct.pack(">BBHHHBBH4s4s", 0x45, 0, total, 0, 0x4000, 64, 6, 0,
                     socket.inet_aton("127.0.0.1"), socket.inet_aton("127.0.0.1"))
    return ip + tcp + payload


def frames_of(segments):
    """The segments re-cut at frame boundaries (FRAMESIZE), each direction's bytes kept: one
    frame to a TCP segment, so that each decoded packet is one frame."""
    pending = {True: b"", False: b""}
    for t, from_client, data in segments:
        pending[from_client] += data
        buffer = pending[from_client]
        while len(buffer) >= 4 and len(buffer) >= struct.unpack(">H", buffer[2:4])[0] > 0:
            size = struct.unpack(">H", buffer[2:4])[0]
            yield t, from_client, buffer[:size]
            buffer = buffer[size:]
        pending[from_client] = buffer
    for from_client, rest in pending.items():
        if rest:
            yield segments[-1][0], from_client, rest


def write_pcap(path, recorders):
    """LINKTYPE_RAW (101): each record an IPv4 packet; a handshake, then the segments."""
    with open(path, "wb") as f:
        f.write(struct.pack("<IHHiIII", 0xA1B2C3D4, 2, 4, 0, 0, 65535, 101))

        def packet(t, data):
            f.write(struct.pack("<IIII", int(t), int((t % 1) * 1e6), len(data), len(data)))
            f.write(data)

        for r in recorders:
            c, s = CLIENT_PORT[r.server_port], r.server_port
            t0 = r.segments[0][0] - 0.001 if r.segments else time.time()
            seq = {True: 1000, False: 5000}
            packet(t0, ip_tcp(c, s, seq[True] - 1, 0, 0x02, b""))
            packet(t0, ip_tcp(s, c, seq[False] - 1, seq[True], 0x12, b""))
            packet(t0, ip_tcp(c, s, seq[True], seq[False], 0x10, b""))
            for t, from_client, data in frames_of(r.segments):
                for at in range(0, len(data), 1400):
                    piece = data[at:at + 1400]
                    src, dst = (c, s) if from_client else (s, c)
                    packet(t, ip_tcp(src, dst, seq[from_client], seq[not from_client], 0x18, piece))
                    seq[from_client] += len(piece)


def tshark_text(capture):
    """tshark's verbose decoding of the synchrophasor layer, every frame."""
    args = ["tshark", "-r", str(capture)]
    for port in PORTS:
        args += ["-d", f"tcp.port=={port},synphasor"]
    args += ["-O", "synphasor"]
    return subprocess.run(args, capture_output=True, text=True, check=True).stdout


NUMBER = r"(-?\d+(?:\.\d+)?(?:e[-+]?\d+)?)"


def decoded_frames(text):
    """Each C37.118 frame tshark decoded: its type, port, fields and stations' values."""
    frames, port = [], None
    for line in text.splitlines():
        item = line.strip()
        if m := re.match(r"Transmission Control Protocol, Src Port: (\d+)", item):
            port = int(m.group(1))
        elif m := re.match(r"IEEE C37.118 Synchrophasor Protocol, (.+?) Frame( \d)?", item):
            frames.append({"port": port, "type": m.group(1) + (m.group(2) or ""), "lines": [],
                           "stations": []})
        elif frames:
            frame = frames[-1]
            frame["lines"].append(item)
            if item.startswith("Station:"):
                frame["stations"].append({"analogs": []})
            elif frame["stations"]:
                station_line(frame["stations"][-1], item)
    return frames


def station_line(station, item):
    """One line of a data frame's station: its phasor, FREQ, DFREQ, analogs."""
    if m := re.search(r"alt *" + NUMBER + r"([+-])j *" + NUMBER + "V", item):
        sign = 1 if m.group(2) == "+" else -1
        station["phasor"] = complex(float(m.group(1)), sign * float(m.group(3)))
        if u := re.search(r"unscaled: +" + NUMBER + r", +" + NUMBER, item):
            station["unscaled"] = (int(u.group(1)), int(u.group(2)))
    elif m := re.match(r"Actual frequency value: " + NUMBER, item):
        station["freq_hz"] = float(m.group(1))
    elif m := re.match(r"Frequency deviation from nominal: " + NUMBER + "mHz", item):
        station["freq_hz"] = 60 + int(m.group(1)) / 1000
    elif m := re.match(r"Rate of change of frequency: " + NUMBER, item):
        station["dfreq"] = float(m.group(1))
    elif m := re.match(r'Analog value #\d+: "[^"]*", ' + NUMBER, item):
        station["analogs"].append(float(m.group(1)))


def field(frame, prefix):
    for line in frame["lines"]:
        if line.startswith(prefix):
            return line[len(prefix):].strip()
    return None


def trajectory(run_dir):
    with open(run_dir / "trajectory.csv") as f:
        rows = list(csv.reader(f))
    return rows[0], [[float(v) for v in r] for r in rows[1:]]


def main():
    wadc, scenario, work, domain = sys.argv[1:5]
    if shutil.which("tshark") is None:
        print("SKIP: tshark is not installed (scripts/install-deps.sh installs it)")
        sys.exit(77)
    work = pathlib.Path(work)
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    run_dir = work / "run"
    shm_before = shm_files()
    round_trip = None
    if len(sys.argv) > 6:
        round_trip = start_round_trip(wadc, scenario, work, *sys.argv[5:7])
    launch = subprocess.Popen([wadc, "launch", scenario, "--out", str(run_dir), "--domain", domain,
                               "--no-plot"])
    recorders = [Recorder(port) for port in PORTS]
    errors = []
    threads = [threading.Thread(target=client, args=(r.server_port, r, errors)) for r in recorders]
    for t in threads:
        t.start()
    send_bad_input(47120)
    for t in threads:
        t.join(timeout=120)
    if launch.wait(timeout=300) != 0:
        fail(f"wadc launch exited with {launch.returncode}")
    if errors:
        fail("; ".join(errors))
    if round_trip:
        await_round_trip(round_trip)
    # Other runs on the machine (other domains) may have made files meanwhile: the ones a live
    # process holds are theirs, this run's processes being gone (expect_nothing_left checks).
    expect_nothing_left(run_dir, shm_before | live_shm())
    capture = work / "c37118.pcap"
    write_pcap(capture, recorders)
    print(f"captured {capture} ({capture.stat().st_size} bytes)")
    check_capture(capture, run_dir)
    check_refusals(json.loads((run_dir / "pmu_gateway.json").read_text()))
    if round_trip:
        check_round_trip(round_trip, work, run_dir)
    print("c37118 checks passed")


def start_round_trip(wadc, scenario, work, client_domain, recorder):
    """The recorder on CLIENT_DOMAIN, then `pmu_gateway --connect` to the float stream."""
    gateway = str(pathlib.Path(wadc).parent / "pmu_gateway")
    (work / "client").mkdir()
    rec = subprocess.Popen([recorder, scenario, client_domain, str(work / "client" / "frames.csv")])
    client = subprocess.Popen([gateway, scenario, "--domain", client_domain, "--run-dir",
                               str(work / "client"), "--connect", "127.0.0.1:47120",
                               "--idcode", "1"],
                              stdout=subprocess.DEVNULL)
    return rec, client


def await_round_trip(processes):
    """The client ends with the stream, the recorder 3 s after its last frame."""
    rec, client = processes
    if client.wait(timeout=60) != 0:
        fail(f"pmu_gateway --connect exited with {client.returncode}")
    if rec.wait(timeout=60) != 0:
        fail(f"pmu_frame_recorder exited with {rec.returncode} (no frame)")


def check_round_trip(processes, work, run_dir):
    """What `pmu_gateway --connect` published equals the run's states within float32."""
    header, rows = trajectory(run_dir)
    col = {h: i for i, h in enumerate(header)}
    ids = [h[:-len(".x.delta")] for h in header if h.endswith(".x.delta")]
    buses = [h[len("f_bus"):-len("_hz")] for h in header if h.startswith("f_bus")]
    with open(work / "client" / "frames.csv") as f:
        samples = list(csv.DictReader(f))
    if len(samples) < len(ids) * len(rows) // 2:
        fail(f"round trip: {len(samples)} samples of a run of {len(rows)} steps x {len(ids)} SGs")
    worst = {"delta": 0.0, "omega": 0.0, "Efd": 0.0, "freq_hz": 0.0}
    for x in samples:
        row, g = rows[int(x["step"])], int(x["generator"])
        if x["valid"] != "1" or float(x["E"]) != 0.0:
            fail(f"round trip: sample {x} not valid or with an E (not carried)")
        for name in ("delta", "omega", "Efd"):
            worst[name] = max(worst[name], abs(float(x[name]) - row[col[f"{ids[g]}.x.{name}"]]))
        f_hz = row[col[f"f_bus{buses[g]}_hz"]]
        worst["freq_hz"] = max(worst["freq_hz"], abs(float(x["bus_frequency_hz"]) - f_hz))
    print(f"round trip: {len(samples)} samples; worst " +
          ", ".join(f"{k} {v:.3g}" for k, v in worst.items()))
    # float32: angles (|angle| < 4 rad) to 2.4e-7, the operating point's angle subtracted;
    # the analogs' deviations (|x| < 10) to 6e-7; 60 Hz to 3.8e-6.
    limits = {"delta": 1e-6, "omega": 1e-6, "Efd": 1e-6, "freq_hz": 4e-6}
    for k, limit in limits.items():
        if worst[k] > limit:
            fail(f"round trip: {k} off by {worst[k]} (float32 resolves {limit})")


def check_capture(capture, run_dir):
    text = tshark_text(capture)
    if "Malformed" in text:
        fail("tshark found a malformed frame: " + text[text.index("Malformed") - 300:][:400])
    frames = decoded_frames(text)
    print(f"tshark decoded {len(frames)} synchrophasor frames")
    bad_crc = [f for f in frames if "[Checksum Status: Good]" not in f["lines"]]
    if bad_crc:
        fail(f"{len(bad_crc)} frames without a good checksum, e.g. {bad_crc[0]['lines'][:5]}")
    header, rows = trajectory(run_dir)
    for port, (fmt, _) in PORTS.items():
        served = [f for f in frames if f["port"] == port]
        types = sorted({f["type"] for f in served})
        print(f"port {port} ({fmt}): {len(served)} frames of types {types}")
        for needed in ("Header", "Configuration 1", "Configuration 2", "Configuration 3", "Data"):
            if needed not in types:
                fail(f"port {port}: no {needed} frame decoded")
        data = [f for f in served if f["type"] == "Data"]
        if len(data) < len(rows) // 2:
            fail(f"port {port}: {len(data)} data frames of a run of {len(rows)} steps")
        check_data(fmt, data, header, rows)


def stamp_s(frame):
    """SOC + FRACSEC / TIME_BASE (1e6) of a decoded frame."""
    soc = datetime.datetime.strptime(field(frame, "SOC time stamp:").replace("  ", " ")[:20],
                                     "%b %d, %Y %H:%M:%S")
    soc_s = (soc - datetime.datetime(1970, 1, 1)).total_seconds()
    return soc_s + int(field(frame, "Fraction of second (raw):")) / 1e6


class Tolerances:
    """What each format (and tshark's printing of it) resolves."""

    def __init__(self, fmt):
        integer = fmt == "int16"
        # FREQ: int16 in mHz; float32 (half an ulp at 60 Hz: 1.9e-6), printed by tshark
        # with 6 significant digits.
        self.freq_hz = 0.5e-3 + 1e-9 if integer else 0.5e-4 + 2e-6
        # DFREQ: int16 in 0.01 Hz/s; float printed with 6 significant digits (relative).
        self.dfreq = 0.5e-2 if integer else 0.0
        self.dfreq_relative = 0.0 if integer else 5e-6
        # Phasor angle: int16 in 1e-4 rad (two roundings in a change); float32.
        self.angle_rad = 1e-4 if integer else 1e-6
        # Magnitude: int16 in the stream's scale per bit (PHUNIT, 1.5 pu full scale).
        scale = math.ceil(1.5 * VOLTAGE_BASE_V / 65535 / 1e-5) * 1e-5
        self.magnitude_v = 0.5 * scale + 1e-3 if integer else 2e5 * 2 ** -23
        # Analogs: int16 in 1e-3; float32 printed by tshark with 3 decimals.
        self.analog = 0.5e-3 + 1e-6


def check_data(fmt, data, header, rows):
    """Each data frame's stations against the trajectory's row of its time stamp."""
    tol = Tolerances(fmt)
    col = {h: i for i, h in enumerate(header)}
    ids = [h[:-len(".x.delta")] for h in header if h.endswith(".x.delta")]
    buses = [h[len("f_bus"):-len("_hz")] for h in header if h.startswith("f_bus")]
    step_s = rows[1][0] - rows[0][0]
    worst = {"time_s": 0.0, "freq_hz": 0.0, "dfreq": 0.0, "angle_rad": 0.0, "magnitude_v": 0.0,
             "analog": 0.0}
    first = None
    for frame in data:
        t = stamp_s(frame)
        step = round(t / step_s)
        if not 0 <= step < len(rows):
            fail(f"{fmt}: data frame at {t} s is no step of the run")
        row = rows[step]
        worst["time_s"] = max(worst["time_s"], abs(t - row[0]))
        if len(frame["stations"]) != len(ids):
            fail(f"{fmt}: {len(frame['stations'])} stations in a data frame, {len(ids)} SGs")
        angles = []
        for g, st in enumerate(frame["stations"]):
            f_hz = row[col[f"f_bus{buses[g]}_hz"]]
            worst["freq_hz"] = max(worst["freq_hz"], abs(st["freq_hz"] - f_hz))
            if step > 0:
                expected = (f_hz - rows[step - 1][col[f"f_bus{buses[g]}_hz"]]) / step_s
                allowed = tol.dfreq + tol.dfreq_relative * abs(expected) + 1e-9
                worst["dfreq"] = max(worst["dfreq"], abs(st["dfreq"] - expected) - allowed)
            magnitude = VOLTAGE_BASE_V * rows[0][col[f"vt_bus{buses[g]}"]]
            if "unscaled" in st:
                scale = math.ceil(1.5 * VOLTAGE_BASE_V / 65535 / 1e-5) * 1e-5
                mag, angle = st["unscaled"][0] * scale, st["unscaled"][1] / 1e4
            else:
                mag, angle = abs(st["phasor"]), cmath.phase(st["phasor"])
            worst["magnitude_v"] = max(worst["magnitude_v"], abs(mag - magnitude))
            angles.append(angle - row[col[f"{ids[g]}.x.delta"]])
            for value, name in zip(st["analogs"], ("omega", "Efd")):
                analog = value * 1e-3 if fmt == "int16" else value
                worst["analog"] = max(worst["analog"], abs(analog - row[col[f"{ids[g]}.x.{name}"]]))
        # The phasor's angle is the operating point's turned by the rotor angle deviation: the
        # angle less the deviation stays where it was in the first frame.
        first = first or angles
        for a, a0 in zip(angles, first):
            worst["angle_rad"] = max(worst["angle_rad"], abs(math.remainder(a - a0, 2 * math.pi)))
    print(f"  {fmt}: {len(data)} data frames; worst " +
          ", ".join(f"{k} {v:.3g}" for k, v in worst.items()))
    limits = {"time_s": 0.5e-6, "freq_hz": tol.freq_hz, "dfreq": 0.0, "angle_rad": tol.angle_rad,
              "magnitude_v": tol.magnitude_v, "analog": tol.analog}
    for k, limit in limits.items():
        if worst[k] > limit:
            fail(f"{fmt}: {k} off by {worst[k]} (the format resolves {limit})")


if __name__ == "__main__":
    main()
