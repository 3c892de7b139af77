#!/usr/bin/env python3
"""volray batch on a real scheduler: a single-node Slurm (munged, slurmctld and slurmd on
localhost, from a generated slurm.conf) runs a batch as a job array of the README's sbatch
script (tools/cluster/volray_array.sbatch); one task is cancelled mid-run (scancel) and
resubmitted alone with --resume. Then the same with GNU parallel: one shard killed
(SIGKILL), rerun by parallel's --resume-failed. Each time the union of the images must be
byte-identical to one process's batch, with no view missing, none rendered twice, and no
temporary left.

  cluster_test.py VOLRAY SCRIPT PHANTOM WORKDIR

Exit 77 (skipped) where the machine cannot run the daemons (their logs printed), or lacks
the programs (under CI=true a failure: tools/setup.sh installs them). Every wait is bounded.
"""
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import time

SKIP = 77
SHARDS = 3
VIEWS = 30  # 10 a shard; a view takes about 0.1-0.3 s here, so a task lasts seconds
CI = os.environ.get("CI") == "true"


def skip(why, even_in_ci=False):
    print(f"cluster test: {why}", file=sys.stderr)
    sys.exit(SKIP if even_in_ci or not CI else 1)


def wait_for(what, condition, seconds):
    until = time.monotonic() + seconds
    while time.monotonic() < until:
        if condition():
            return
        time.sleep(0.05)
    raise AssertionError(f"timed out after {seconds} s waiting for {what}")


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def write_batch(folder, phantom):
    """A manifest of one orbit job writing out/NN.png beside it."""
    os.makedirs(folder)
    with open(os.path.join(folder, "scene.json"), "w") as f:
        f.write('{"volume": "%s", "transfer_function": "ramp", "camera": {"elevation": 15},'
                ' "render": {"width": 256, "height": 256, "step": 0.05}}\n' % phantom)
    with open(os.path.join(folder, "jobs.json"), "w") as f:
        f.write('{"jobs": [{"scene": "scene.json", "orbit": {"frames": %d},'
                ' "output": "out/{frame:02}.png"}]}\n' % VIEWS)


def outputs(folder):
    out = os.path.join(folder, "out")
    return sorted(os.listdir(out)) if os.path.isdir(out) else []


def shard_images(folder, shard):
    """The images of shard `shard` (1-based) present: views shard-1, shard-1+N, ..."""
    names = set(outputs(folder))
    return [k for k in range(shard - 1, VIEWS, SHARDS) if f"{k:02}.png" in names]


def read(path):
    with open(path, "rb") as f:
        return f.read()


def check_union(folder, reference, logs):
    """The union equals the reference's images byte for byte; each view reported done at
    most once over every log (none rendered twice)."""
    want, got = outputs(reference), outputs(folder)
    assert got == want, f"{folder}: files differ from one process's batch:\n" \
        f"missing {sorted(set(want) - set(got))}\nextra {sorted(set(got) - set(want))}"
    for name in want:
        if name.endswith(".png"):
            assert read(os.path.join(folder, "out", name)) == \
                read(os.path.join(reference, "out", name)), f"{folder}/out/{name} differs"
    done = {}
    for log in logs:
        for m in re.finditer(r"^\[\d+/\d+\] (\S+\.png) \(", read(log).decode(), re.M):
            done[m.group(1)] = done.get(m.group(1), 0) + 1
    twice = [p for p, n in done.items() if n > 1]
    assert not twice, f"rendered twice: {twice}"
    # A view is reported once the next has rendered (its file is written meanwhile), so the
    # killed task's last whole image may have gone unreported: the rerun skips it.
    assert len(done) >= VIEWS - 1, f"only {len(done)} views reported done"
    print(f"  {len(want) // 2} images identical to one process's; {len(done)} reported done "
          f"once each (the other whole on disk before its report, skipped by the rerun)")


class Slurm:
    """munged, slurmctld and slurmd of this test only: own key, socket, ports and state."""

    def __init__(self, root):
        self.root, self.procs = root, []
        for d in ("munge", "state", "spool", "log"):
            os.makedirs(os.path.join(root, d))
        os.chmod(os.path.join(root, "munge"), 0o711)
        key = os.path.join(root, "munge", "munge.key")
        subprocess.run(["mungekey", "--create", f"--keyfile={key}", "--force"], check=True)
        os.chmod(key, 0o600)
        self.socket = os.path.join(root, "munge", "munge.socket")
        subprocess.run(["munged", "--force", f"--key-file={key}", f"--socket={self.socket}",
                        f"--pid-file={root}/munge/munged.pid",
                        f"--log-file={root}/munge/munged.log",
                        f"--seed-file={root}/munge/munged.seed"], check=True, timeout=30)
        host = socket.gethostname().split(".")[0]
        self.conf = os.path.join(root, "slurm.conf")
        with open(self.conf, "w") as f:
            f.write(f"""ClusterName=volray-test
SlurmctldHost={host}(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort={free_port()}
SlurmdPort={free_port()}
AuthType=auth/munge
AuthInfo=socket={self.socket}
CredType=cred/munge
StateSaveLocation={root}/state
SlurmdSpoolDir={root}/spool
SlurmctldPidFile={root}/slurmctld.pid
SlurmdPidFile={root}/slurmd.pid
SlurmctldLogFile={root}/log/slurmctld.log
SlurmdLogFile={root}/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
NodeName={host} NodeAddr=127.0.0.1 CPUs={os.cpu_count()} State=UNKNOWN
PartitionName=main Nodes={host} Default=YES MaxTime=INFINITE State=UP
""")
        os.environ["SLURM_CONF"] = self.conf
        for daemon in ("slurmctld", "slurmd"):
            log = open(os.path.join(root, "log", daemon + ".out"), "w")
            self.procs.append(subprocess.Popen([daemon, "-D", "-f", self.conf], stdout=log,
                                               stderr=subprocess.STDOUT))
        try:
            wait_for("the node to be idle", lambda: "idle" in subprocess.run(
                ["sinfo", "-h", "-o", "%T"], capture_output=True, text=True,
                timeout=10).stdout, 60)
        except AssertionError:
            for daemon in ("slurmctld", "slurmd"):
                print(read(os.path.join(root, "log", daemon + ".out")).decode()[-2000:],
                      file=sys.stderr)
            self.stop()
            skip("the Slurm daemons did not come up on this machine (logs above)", True)

    def stop(self):
        subprocess.run(["scancel", "--full", "--user=root"], capture_output=True, timeout=30)
        for p in self.procs:
            p.terminate()
        for p in self.procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait(timeout=20)
        subprocess.run(["munged", "--stop", f"--socket={self.socket}"], capture_output=True,
                       timeout=30)


def sbatch(args, cwd):
    r = subprocess.run(["sbatch", "--parsable", f"--export=ALL,SHARDS={SHARDS}"] + args,
                       cwd=cwd, capture_output=True, text=True, timeout=30)
    assert r.returncode == 0, f"sbatch: {r.stderr}"
    return r.stdout.strip().split(";")[0]


def finished(job):
    r = subprocess.run(["squeue", "-h", "-j", job], capture_output=True, text=True, timeout=10)
    return r.returncode != 0 or not r.stdout.strip()


def test_slurm(root, script, reference, phantom):
    folder = os.path.join(root, "slurm")
    write_batch(folder, phantom)
    slurm = Slurm(os.path.join(root, "slurmd"))
    try:
        start = time.monotonic()
        job = sbatch([f"--array=0-{SHARDS - 1}", script, "jobs.json"], folder)
        # Task 1 (shard 2) cancelled once two of its images exist.
        wait_for("task 1's second image", lambda: len(shard_images(folder, 2)) >= 2, 120)
        r = subprocess.run(["scancel", f"{job}_1"], capture_output=True, text=True, timeout=30)
        assert r.returncode == 0, f"scancel: {r.stderr}"
        wait_for("the array to end", lambda: finished(job), 300)
        kept = shard_images(folder, 2)
        assert len(kept) < VIEWS // SHARDS, "task 1 ended before it was cancelled"
        print(f"  slurm: task 1 cancelled with {len(kept)} of {VIEWS // SHARDS} images")
        rerun = sbatch(["--array=1", script, "jobs.json", "--resume"], folder)
        wait_for("the resubmitted task to end", lambda: finished(rerun), 300)
        log = read(os.path.join(folder, f"volray-{rerun}_1.log")).decode()
        assert re.search(rf"\d+ done, {len(kept)} skipped, 0 failed", log), log
        logs = [os.path.join(folder, f) for f in os.listdir(folder) if f.endswith(".log")]
        check_union(folder, reference, logs)
        print(f"  slurm: array, cancel and resubmit in {time.monotonic() - start:.1f} s")
    finally:
        slurm.stop()


def shard_process(folder, shard):
    """The pid of the volray process rendering `shard` of the batch in `folder`."""
    manifest = os.path.join(folder, "jobs.json")
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            args = read(f"/proc/{pid}/cmdline").split(b"\0")
        except OSError:
            continue
        if manifest.encode() in args and f"{shard}/{SHARDS}".encode() in args and \
                args[0].endswith(b"volray"):
            return int(pid)
    return None


def test_parallel(root, reference, phantom):
    folder = os.path.join(root, "parallel")
    write_batch(folder, phantom)
    start = time.monotonic()
    manifest = os.path.join(folder, "jobs.json")
    command = ["parallel", "--will-cite", "--joblog", "jobs.log", "-j", str(SHARDS),
               "volray", "batch", manifest, "--shard", "{}/%d" % SHARDS, "--resume",
               "--progress", "lines", ">", "shard-{}.log", "2>&1", ":::"] + \
        [str(i) for i in range(1, SHARDS + 1)]
    first = subprocess.Popen(command, cwd=folder)
    wait_for("shard 2's second image", lambda: len(shard_images(folder, 2)) >= 2, 120)
    pid = shard_process(folder, 2)
    assert pid, "shard 2's process is not running"
    os.kill(pid, signal.SIGKILL)
    os.rename(os.path.join(folder, "shard-2.log"), os.path.join(folder, "shard-2.killed.log"))
    assert first.wait(timeout=300) != 0, "parallel did not see the killed shard fail"
    kept = shard_images(folder, 2)
    print(f"  parallel: shard 2 killed with {len(kept)} of {VIEWS // SHARDS} images")
    again = subprocess.run(command[:1] + ["--resume-failed"] + command[1:], cwd=folder,
                           timeout=300)
    assert again.returncode == 0, "parallel --resume-failed failed"
    joblog = read(os.path.join(folder, "jobs.log")).decode().splitlines()[1:]
    assert len(joblog) == SHARDS + 1, f"expected shard 2 run twice: {joblog}"
    logs = [os.path.join(folder, f) for f in os.listdir(folder) if f.endswith(".log")
            and f != "jobs.log"]
    check_union(folder, reference, logs)
    print(f"  parallel: run, kill and --resume-failed in {time.monotonic() - start:.1f} s")


def main():
    volray, script, phantom, root = sys.argv[1:5]
    missing = [p for p in ("munged", "mungekey", "slurmctld", "slurmd", "sbatch", "scancel",
                           "squeue", "sinfo", "parallel") if not shutil.which(p)]
    if missing:
        skip(f"missing {', '.join(missing)} (tools/setup.sh installs slurm-wlm, munge, parallel)")
    if os.geteuid() != 0:
        skip("the Slurm daemons of this test run as root", True)
    os.environ["PATH"] = os.path.dirname(os.path.abspath(volray)) + os.pathsep + os.environ["PATH"]
    shutil.rmtree(root, ignore_errors=True)
    os.makedirs(root)
    phantom = os.path.abspath(phantom)
    reference = os.path.join(root, "one")
    write_batch(reference, phantom)
    start = time.monotonic()
    subprocess.run([volray, "batch", os.path.join(reference, "jobs.json"), "--progress", "none"],
                   check=True, timeout=300, stdout=subprocess.DEVNULL)
    print(f"  one process: {VIEWS} views in {time.monotonic() - start:.1f} s")
    test_slurm(root, os.path.abspath(script), reference, phantom)
    test_parallel(root, reference, phantom)
    print("cluster test: passed")


if __name__ == "__main__":
    main()
