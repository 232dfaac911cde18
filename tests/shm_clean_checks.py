#!/usr/bin/python3
"""`wadc shm-clean` removes what dead Fast DDS participants left in /dev/shm, nothing alive.

Makes two fake SHM transport ports and two fake segments as Fast DDS names them (a port:
fastrtps_port<N>, its lock fastrtps_port<N>_el, its mutex sem.fastrtps_port<N>_mutex; a
segment: fastrtps_<16 hex>, its lock ..._el), on port numbers no domain here uses. This
process holds an flock on one lock of each kind, as a live owner does; the others are
zombies. After `wadc shm-clean`, the zombies' files are gone and the held ones are all there.
Usage: shm_clean_checks.py WADC
"""
import fcntl
import os
import subprocess
import sys

SHM = "/dev/shm"


def fail(msg):
    sys.exit("FAIL: " + msg)


def make(names):
    for n in names:
        with open(os.path.join(SHM, n), "wb") as f:
            f.write(b"\0" * 64)


def main():
    wadc = sys.argv[1]
    pid = os.getpid() % 10000
    live_port, dead_port = f"fastrtps_port{60000 + pid % 2000}", f"fastrtps_port{62000 + pid % 2000}"
    live_segment, dead_segment = f"fastrtps_{pid:04d}aaaaaaaaaaaa", f"fastrtps_{pid:04d}bbbbbbbbbbbb"
    live = [live_port, live_port + "_el", f"sem.{live_port}_mutex", live_segment, live_segment + "_el"]
    dead = [dead_port, dead_port + "_el", f"sem.{dead_port}_mutex", dead_segment, dead_segment + "_el"]
    make(live + dead)
    holders = [open(os.path.join(SHM, n), "rb") for n in (live_port + "_el", live_segment + "_el")]
    try:
        for h in holders:
            fcntl.flock(h, fcntl.LOCK_SH)  # what a live participant holds
        subprocess.run([wadc, "shm-clean", "--domain", "99"], check=True, capture_output=True)
        left = set(os.listdir(SHM))
        if not set(live) <= left:
            fail(f"removed what a live process holds: {sorted(set(live) - left)}")
        if set(dead) & left:
            fail(f"left zombies behind: {sorted(set(dead) & left)}")
        print(f"removed the {len(dead)} files of a dead port and segment, kept the {len(live)} held ones")
    finally:
        for h in holders:
            h.close()
        for n in live + dead:
            if os.path.exists(os.path.join(SHM, n)):
                os.remove(os.path.join(SHM, n))
    print("shm clean checks passed")


if __name__ == "__main__":
    main()
