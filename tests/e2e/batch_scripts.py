"""The Slurm recipe of docs/results.md, dry and real: tools/batch/study_shard.sbatch and
submit_study.sh pass `bash -n`; under stand-ins for squeue, scontrol and sbatch (which log their
arguments) each array task runs its shard of the smoke study with the job's time left less the
margin as its wall time, a suspended shard (exit 4) requeues its own task, and the submit
script makes the array and a merge that depends on it. The merge command it submits, run as
written, joins the three shards into every row of the study.

    batch_scripts.py HOPPER STUDY SOURCE_DIR WORKDIR
"""
import os
import shlex
import shutil
import stat
import subprocess
import sys

import h5py

hopper, study, source, work = sys.argv[1:5]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
bin_dir, log = os.path.join(work, "bin"), os.path.join(work, "calls.log")
os.makedirs(bin_dir)
shard_script = os.path.join(source, "tools/batch/study_shard.sbatch")
submit_script = os.path.join(source, "tools/batch/submit_study.sh")
for script in (shard_script, submit_script):
    subprocess.run(["bash", "-n", script], check=True)


def stand_in(name, body):
    path = os.path.join(bin_dir, name)
    with open(path, "w") as f:
        f.write(f"#!/bin/bash\n{{ printf '%s' {name}; printf ' %q' \"$@\"; echo; }} >> {log}\n{body}\n")
    os.chmod(path, os.stat(path).st_mode | stat.S_IEXEC)
    return path


stand_in("squeue", 'echo "${FAKE_LEFT:-0:20:00}"')
stand_in("scontrol", "")
stand_in("sbatch", "echo 1234")
fake_hopper = stand_in("fake-hopper", "exit 4")


def calls():
    with open(log) as f:
        return f.read().splitlines()


def task(k, hopper_path, left="0:20:00"):
    env = dict(os.environ, PATH=bin_dir + os.pathsep + os.environ["PATH"], HOPPER=hopper_path,
               SLURM_ARRAY_TASK_ID=str(k), SLURM_ARRAY_TASK_COUNT="3", SLURM_JOB_ID="99",
               SLURM_ARRAY_JOB_ID="98", SLURM_CPUS_PER_TASK="1", FAKE_LEFT=left)
    return subprocess.run(["bash", shard_script, study, os.path.join(work, "out")], env=env,
                          capture_output=True, text=True)


# a suspended shard requeues its own task; the wall time is the job's time left less the margin
p = task(1, fake_hopper, left="1-00:10:00")
assert p.returncode == 0, p.stderr
hop = [c for c in calls() if c.startswith("fake-hopper")][-1].split()
assert hop[hop.index("--shard") + 1] == "1/3" and hop[hop.index("--wall-time") + 1] == str(86400 + 600 - 300), hop
assert "scontrol requeue 98_1" in calls(), calls()
p = task(1, fake_hopper, left="04:00")  # too little time left: nothing starts
assert p.returncode != 0 and "nothing started" in p.stderr, p.stderr

# the real shards, then the submitted merge as written
for k in range(3):
    p = task(k, hopper)
    assert p.returncode == 0, (k, p.stdout, p.stderr)
out_dir = os.path.join(work, "out")
env = dict(os.environ, PATH=bin_dir + os.pathsep + os.environ["PATH"], HOPPER=hopper)
p = subprocess.run(["bash", submit_script, study, out_dir, "3", "--time=02:00:00"], env=env,
                   capture_output=True, text=True, check=True)
submitted = [c for c in calls() if c.startswith("sbatch")]
assert "--array=0-2" in submitted[0] and "--time=02:00:00" in submitted[0], submitted
assert "--dependency=afterok:1234" in submitted[1], submitted
wrap = shlex.split(submitted[1])[-1]  # --wrap=COMMAND, the last argument
assert wrap.startswith("--wrap="), wrap
merge = shlex.split(wrap[len("--wrap="):])
subprocess.run(merge, check=True)
with h5py.File(merge[3], "r") as f:
    rows = f["results"][...]
    assert len(rows) == 6 and sorted(set(rows["replica"])) == [0, 1, 2], rows
print("the array tasks run their shards in the job's time, requeue when suspended; the "
      "dependent merge joins them")
