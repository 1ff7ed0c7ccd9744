"""Plan, shards and merge: --plan counts what is left (the model, then the measured rows); the smoke study run whole, and as 3 shards (hopper study --shard k/3) merged
by hopper merge, must give the same file: the same rows field by field except the wall time,
the same study text, configurations and scenes. Then what merge must refuse or report: a
replica given twice with different content (an error naming both files), given twice
identically (kept once), a missing shard (its replicas reported), another study's file, and a
file of another build (refused unless --accept-build, then both builds listed).

    study_shards.py HOPPER STUDY WORKDIR
"""
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np

hopper, study, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
os.chdir(work)


def run(*args, ok=True):
    p = subprocess.run([hopper, *args], capture_output=True, text=True)
    assert (p.returncode == 0) == ok, (args, p.returncode, p.stdout, p.stderr)
    return p.stdout + p.stderr


def rows(path):
    with h5py.File(path, "r") as f:
        r = f["results"][...]
        return [tuple(x[n] for n in r.dtype.names if n != "wall_seconds") for x in r]


plan = run("study", study, "--out", "whole.h5", "--plan", "--threads", "1")
assert "6 replicas left" in plan and "(pack shared by 2)" in plan, plan
assert not os.listdir("."), "--plan writes nothing"
run("study", study, "--out", "whole.h5", "--quiet", "--threads", "1")
plan = run("study", study, "--out", "whole.h5", "--plan", "--threads", "1")
assert "0 replicas left" in plan and "3 rows" in plan, plan  # measured rows replace the model
plan = run("study", study, "--shard", "1/3", "--plan", "--threads", "1")
assert "2 replicas left" in plan and "1 replicas each in this shard" in plan, plan
shards = []
for k in range(3):
    out = run("study", study, "--shard", f"{k}/3", "--quiet", "--threads", "1")
    shards.append(f"smoke.shard-{k}-of-3.h5")
    assert f"(shard {k}/3)" in out, out
    with h5py.File(shards[-1], "r") as f:
        assert sorted(set(f["results"]["replica"] % 3)) == [k], "a shard runs only its replica indices"
print(run("merge", "merged.h5", *shards))
assert rows("merged.h5") == rows("whole.h5"), "the merged shards differ from the whole run"
with h5py.File("merged.h5", "r") as m, h5py.File("whole.h5", "r") as w:
    for key in ("study_text", "program", "builds", "replicas_per_configuration"):
        assert m.attrs[key] == w.attrs[key], key
    assert np.array_equal(m["configurations"][...], w["configurations"][...])
    for k in w["scenes"]:
        assert dict(m["scenes"][k].attrs) == dict(w["scenes"][k].attrs), k
print("3 shards merged = the whole run, row for row")

# a replica given twice: identical rows are kept once, different ones are an error
out = run("merge", "twice.h5", shards[0], shards[0], shards[1], shards[2])
assert "2 replicas given twice" in out and rows("twice.h5") == rows("whole.h5"), out
shutil.copy(shards[1], "altered.h5")
with h5py.File("altered.h5", "r+") as f:
    r = f["results"][...]
    r["avalanche_size"][0] += 1
    f["results"][...] = r
out = run("merge", "bad.h5", *shards, "altered.h5", ok=False)
assert "hold different rows" in out and shards[1] in out and "altered.h5" in out, out
assert not os.path.exists("bad.h5")

# a missing shard is reported, per configuration, with its replica indices
out = run("merge", "partial.h5", shards[0], shards[2])
assert "configuration 0: 1 missing (1)" in out and "configuration 1: 1 missing (1)" in out, out

# another study, another build
shutil.copy(shards[1], "other_study.h5")
with h5py.File("other_study.h5", "r+") as f:
    f.attrs["study_text"] = f.attrs["study_text"] + "\n# changed"
out = run("merge", "x.h5", shards[0], "other_study.h5", ok=False)
assert "another study" in out, out
shutil.copy(shards[1], "other_build.h5")
with h5py.File("other_build.h5", "r+") as f:
    f.attrs["program"] = "hopper 0.1.0 (git 0123456789ab)"
    f.attrs["builds"] = "hopper 0.1.0 (git 0123456789ab)"
out = run("merge", "x.h5", shards[0], "other_build.h5", ok=False)
assert "0123456789ab" in out and "--accept-build" in out, out
run("merge", "accepted.h5", shards[0], "other_build.h5", shards[2], "--accept-build")
with h5py.File("accepted.h5", "r") as f:
    builds = f.attrs["builds"].split("\n")
    assert len(builds) == 2 and "hopper 0.1.0 (git 0123456789ab)" in builds, builds
# and a study continued by another build is refused the same way
out = run("study", study, "--shard", "1/3", "--out", "other_build.h5", "--quiet", ok=False)
assert "was written by hopper 0.1.0" in out, out
print("duplicates, gaps, another study and another build: refused or reported as they must be")

# the plan prices the rows left at this CPU's rate: the rows already there place them between
# a start-up clog and a flow by their simulated discharge, so their wall time (another machine,
# a GPU pool's slot, shared cores) does not move it
def expected_hours(plan):
    return [float(line.split("|")[5].split()[0]) for line in plan.splitlines()
            if line.startswith("| 0 ") or line.startswith("| 1 ")]


shutil.copy("partial.h5", "slow.h5")
with h5py.File("slow.h5", "r+") as f:
    r = f["results"][...]
    r["wall_seconds"] *= 1000
    f["results"][...] = r
fast = run("study", study, "--out", "partial.h5", "--plan", "--threads", "1")
slow = run("study", study, "--out", "slow.h5", "--plan", "--threads", "1")
assert "1 replicas left" not in fast and "2 replicas left" in fast, fast
# the step is timed anew by each plan: equal within that timing, where the rows' wall would give 1000 x
assert len(expected_hours(fast)) == 2, fast
assert all(b <= 1.5 * a + 0.02 for a, b in zip(expected_hours(fast), expected_hours(slow))), (fast, slow)
print("the plan of a partial study does not depend on the wall time its rows took")
