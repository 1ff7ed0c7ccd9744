"""The smoke study end to end, and resumability: run it uninterrupted; run it again into another
file, kill -9 it once rows are in its journal and a replica is in flight, check the file is
readable, start the same command again, and compare: the resumed file must hold the rows of
the uninterrupted one (all fields but the wall time), and no journal may be left. Then the
same with SIGTERM, which suspends the study: exit code 4, the replica in flight saved beside
the results, continued from there by the next run, which must again give the reference rows.
Then a wall-time budget of 1.5 replicas: the run starts no replica it expects to outlast the
budget, drains, exits with 4, and the next run completes the rows. Last, the sweep's last
configuration alone in a study of one replica gives replica 0's row of the sweep.

    study_resume.py HOPPER STUDY WORKDIR
"""
import os
import signal
import subprocess
import sys
import time

import h5py

hopper, study, work = sys.argv[1:4]
os.makedirs(work, exist_ok=True)
full, cut = os.path.join(work, "full.h5"), os.path.join(work, "cut.h5")
for path in (full, cut, cut + ".rank0.journal"):
    if os.path.exists(path):
        os.remove(path)


def rows(path):
    with h5py.File(path, "r") as f:
        r = f["results"][...]
        return sorted(tuple(x[n] for n in r.dtype.names if n != "wall_seconds") for x in r)


subprocess.run([hopper, "study", study, "--out", full, "--quiet", "--threads", "1"], check=True)
reference = rows(full)
with h5py.File(full, "r") as f:
    expected = int(f.attrs["replicas_per_configuration"]) * len(f["configurations"])
assert len(reference) == expected, (len(reference), expected)


def interrupt(out, sig, times=1):
    """Starts the study into `out`, sends `sig` (`times` times, 0.01 s apart) once a row is
    journaled and the next replica is in flight; returns the exit code and the rows readable in
    the file afterwards."""
    journal = out + ".rank0.journal"
    p = subprocess.Popen([hopper, "study", study, "--out", out, "--quiet", "--threads", "1"])
    deadline = time.time() + 300
    while (not os.path.exists(journal) or os.path.getsize(journal) == 0) and time.time() < deadline:
        time.sleep(0.05)
    assert os.path.getsize(journal) > 0, "no row was journaled"
    time.sleep(1.5)  # the next replica is in flight
    for k in range(times):
        if k:
            time.sleep(0.01)
        if p.poll() is None:
            p.send_signal(sig)
    code = p.wait()
    readable = rows(out)
    assert len(readable) < expected, "the study finished before it was stopped; nothing was tested"
    return code, readable


journal = cut + ".rank0.journal"
_, before = interrupt(cut, signal.SIGKILL)

subprocess.run([hopper, "study", study, "--out", cut, "--quiet", "--threads", "1"], check=True)
after = rows(cut)
assert after == reference, "the resumed study's rows differ from the uninterrupted run's"
assert not os.path.exists(journal), "the journal was left behind"
print(f"killed with {len(before)} of {expected} rows readable in the file; resumed: all "
      f"{len(after)} rows equal to the uninterrupted run's")

term = os.path.join(work, "suspended.h5")
inflight = term + ".rank0.inflight.h5"
for path in (term, term + ".rank0.journal", inflight):
    if os.path.exists(path):
        os.remove(path)
# twice: `timeout` sends SIGTERM to the command and again to its process group, and batch
# systems may repeat it; a repeated SIGTERM is the same request, not an order to die at once
code, before = interrupt(term, signal.SIGTERM, times=2)
assert code == 4, f"a study stopped by SIGTERM exits with 4 (suspended), not {code}"
assert os.path.exists(inflight), "the suspended study saved no replica in flight"
resumed = subprocess.run([hopper, "study", study, "--out", term, "--threads", "1"],
                         capture_output=True, text=True)
assert resumed.returncode == 0, resumed.stderr
assert "continuing the replicas in flight" in resumed.stderr, resumed.stderr
assert rows(term) == reference, "the suspended and continued study's rows differ"
assert not os.path.exists(inflight), "the saved replicas in flight were left behind"
print(f"suspended with {len(before)} of {expected} rows done and a replica in flight; continued "
      f"from the saved state: all rows equal to the uninterrupted run's")

budgeted = os.path.join(work, "budgeted.h5")
for path in (budgeted, budgeted + ".rank0.journal", budgeted + ".rank0.inflight.h5"):
    if os.path.exists(path):
        os.remove(path)
with h5py.File(full, "r") as f:  # the first replica to run is replica 0 of configuration 0
    r = f["results"][...]
    first = float(r["wall_seconds"][(r["configuration"] == 0) & (r["replica"] == 0)][0])
budget = 1.5 * first  # the second is expected to take as long as the first: not started
t0 = time.time()
run = subprocess.run([hopper, "study", study, "--out", budgeted, "--threads", "1",
                      "--wall-time", f"{budget:.3f}s"], capture_output=True, text=True)
took = time.time() - t0
assert run.returncode == 4, f"a study out of wall time exits with 4, not {run.returncode}: {run.stderr}"
done = rows(budgeted)
assert len(done) < expected, len(done)
# a machine busier now than during the reference run may take longer than the whole budget for
# the first replica, which is then saved in flight rather than finished
assert len(done) > 0 or took >= budget, f"no row in {took:.1f} s of a {budget:.1f} s budget"
if took < budget:  # the first replica ended in time: the second was expected not to
    assert "no new replicas, the pool drains" in run.stderr, run.stderr
    assert not os.path.exists(budgeted + ".rank0.inflight.h5"), "a drained pool has nothing in flight"
    assert "no replica was in flight" in run.stdout, run.stdout
subprocess.run([hopper, "study", study, "--out", budgeted, "--quiet", "--threads", "1"], check=True)
assert rows(budgeted) == reference, "the budgeted and completed study's rows differ"
print(f"wall-time budget {budget:.1f} s (1.5 first replicas): stopped after {took:.1f} s with "
      f"{len(done)} of {expected} rows; the next run completed them")

# paired configurations: a configuration's rows depend on its scene and the study's seed, not on
# where it stands in the sweep, so a study of the last configuration alone gives its rows (what
# lets input/studies/clog_window.yaml take its 0.3 s rows from flat_orifice_200.yaml)
with h5py.File(full, "r") as f:
    last = len(f["configurations"]) - 1
    label = f["scenes"][str(last)].attrs["label"]
    label = label.decode() if isinstance(label, bytes) else str(label)
key, value = (part.strip() for part in label.split("=", 1))
with open(study) as f:
    top = dict(line.split(":", 1) for line in f if line.startswith(("scene:", "seed:")))
scene = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(study)), top["scene"].strip()))
alone_study = os.path.join(work, "last_alone.yaml")
with open(alone_study, "w") as f:
    f.write(f"scene: {scene}\nreplicas: 1\nseed: {top['seed'].strip()}\nsweep:\n  {key}: [{value}]\n")
alone = os.path.join(work, "last_alone.h5")
if os.path.exists(alone):
    os.remove(alone)
subprocess.run([hopper, "study", alone_study, "--out", alone, "--quiet", "--threads", "1"], check=True)
with h5py.File(alone, "r") as f, h5py.File(full, "r") as g:
    a, r = f["results"][...], g["results"][...]
    want = r[(r["configuration"] == last) & (r["replica"] == 0)][0]
    got = a[0]
    differ = [n for n in r.dtype.names if n not in ("configuration", "wall_seconds") and got[n] != want[n]]
assert not differ, f"configuration {last} alone gives another row: {differ}"
print(f"configuration {last} ({label}) alone in a study: replica 0's row equals the sweep's")
