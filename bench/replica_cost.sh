#!/usr/bin/env bash
# What a study replica costs on this CPU (bench/results/cpu.md, "Cost of a study replica"): the
# study scene at D = 3 d softened to E x 0.001 with the early clog rule, replicas 0-19 of seed 1.
#
#   bash bench/replica_cost.sh WORKDIR [HOPPER]          HOPPER: default build/hopper
#   BASELINE=OLD_HOPPER bash bench/replica_cost.sh ...   also the baseline binary, as it ran
#   PYTHON=/usr/bin/python3 ...                          a Python with numpy and h5py
#
# 1. hopper bench --replica (replica 0, 1 and 2 threads) with the scene's skin 0.1 d and with
#    neighbor_skin: auto: the per-stage profile of each.
# 2. The 20 replicas as a study runs them: one at a time on all cores with the 0.1 d skin (the
#    baseline binary if given), and as two processes of one thread each with the auto skin.
#    Prints the wall time of each and the avalanche sizes, which must be the same.
set -euo pipefail
work=${1:?usage: bash bench/replica_cost.sh WORKDIR [HOPPER]}
here=$(cd "$(dirname "$0")/.." && pwd)
hopper=${2:-$here/build/hopper}
baseline=${BASELINE:-$hopper}
mkdir -p "$work"
scene=$work/flat_D3_E0.001.yaml
sed 's/^time_step: 5.0e-7.*/time_step: 5.0e-7\nyoung_modulus_scale: 0.001/' "$here/input/flat_D3.yaml" > "$scene"
sed 's/^neighbor_skin: .*/neighbor_skin: auto/' "$scene" > "$work/flat_D3_E0.001_auto.yaml"
"$hopper" bench --replica --scene "$scene" --threads 1 2
"$hopper" bench --replica --scene "$work/flat_D3_E0.001_auto.yaml" --threads 1 2
t0=$(date +%s.%N)
"$baseline" run "$scene" --replicas 20 --out "$work/one_at_a_time.h5" --overwrite --quiet --no-final-snapshot > /dev/null
t1=$(date +%s.%N)
"$hopper" run "$work/flat_D3_E0.001_auto.yaml" --replicas 10 --out "$work/two_a.h5" --overwrite --quiet \
    --threads 1 --no-final-snapshot > /dev/null &
"$hopper" run "$work/flat_D3_E0.001_auto.yaml" --replicas 10 --first-replica 10 --out "$work/two_b.h5" \
    --overwrite --quiet --threads 1 --no-final-snapshot > /dev/null
wait
t2=$(date +%s.%N)
"${PYTHON:-python3}" - "$work" "$t0" "$t1" "$t2" <<'PY'
import sys, h5py, numpy as np
work, t0, t1, t2 = sys.argv[1], *map(float, sys.argv[2:])
one = h5py.File(f"{work}/one_at_a_time.h5")["results"][...]
two = np.concatenate([h5py.File(f"{work}/two_{k}.h5")["results"][...] for k in "ab"])
print(f"one at a time, all cores, skin 0.1 d: {t1 - t0:.1f} s for 20, {(t1 - t0) / 20:.2f} s a replica")
print(f"two processes of one thread, skin auto: {t2 - t1:.1f} s for 20, {(t2 - t1) / 20:.2f} s a replica "
      f"({(t2 - t1) / (t1 - t0):.3f} of the first)")
same = np.array_equal(np.sort(one, order="replica")["avalanche_size"], np.sort(two, order="replica")["avalanche_size"])
print("avalanche sizes", "identical" if same else "DIFFER", list(np.sort(one, order="replica")["avalanche_size"]))
PY
