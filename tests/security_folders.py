#!/usr/bin/python3
"""Two security folders of one scenario (tests/CMakeLists.txt: the fixture security.folders).

`wadc security init` twice into WORK_DIR/project and WORK_DIR/rogue: the same identities under
two CAs, for the tests of what a participant of another CA can do. Checks that init made
what docs/security.md says, for every identity of every role:
  - a certificate that verifies against its own folder's CA and not against the other's;
  - a governance and a permissions document that verify as S/MIME signed by that CA;
  - a second init into a folder that holds a CA is refused.
Usage: security_folders.py WADC SCENARIO WORK_DIR
"""
import pathlib
import shutil
import subprocess
import sys

from dds_test_support import fail

OPENSSL = "/usr/bin/openssl"


def verifies(args):
    return subprocess.run([OPENSSL, *args], capture_output=True).returncode == 0


def check_folder(folder, other):
    ca, other_ca = folder / "ca.cert.pem", other / "ca.cert.pem"
    identities = sorted(p.name for p in (folder / "identities").iterdir())
    expected = {"grid_sim", "trainer", "sweep", "area-1", "area-5", "vsc-V1", "vsc-V3",
                "trainer-worker-1", "scenario-worker-1"}
    if not expected <= set(identities):
        fail(f"{folder}: identities {identities} lack {sorted(expected - set(identities))}")
    for name in identities:
        cert = folder / "identities" / name / "cert.pem"
        if not verifies(["verify", "-CAfile", str(ca), str(cert)]):
            fail(f"{cert} does not verify against {ca}")
        if verifies(["verify", "-CAfile", str(other_ca), str(cert)]):
            fail(f"{cert} verifies against the other folder's CA {other_ca}")
        documents = [folder / "governance.p7s", folder / "identities" / name / "permissions.p7s"]
        for doc in documents:
            if not verifies(["smime", "-verify", "-text", "-in", str(doc), "-CAfile", str(ca), "-out", "/dev/null"]):
                fail(f"{doc} is not signed by {ca}")
    return identities


def main():
    wadc, scenario, work = sys.argv[1], sys.argv[2], pathlib.Path(sys.argv[3])
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    for name in ("project", "rogue"):
        subprocess.run([wadc, "security", "init", scenario, "--out", str(work / name), "--workers", "2"], check=True)
    identities = check_folder(work / "project", work / "rogue")
    check_folder(work / "rogue", work / "project")
    again = subprocess.run([wadc, "security", "init", scenario, "--out", str(work / "project")],
                           capture_output=True, text=True)
    if again.returncode != 2 or "already holds a CA" not in again.stderr + again.stdout:
        fail(f"a second init into the folder was not refused: {again.returncode} {again.stderr}")
    print(f"{len(identities)} identities in each folder")
    print("security folders made")


if __name__ == "__main__":
    main()
