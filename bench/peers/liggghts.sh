#!/usr/bin/env bash
# hopper's CPU backend against LIGGGHTS 3.8 (Debian's liggghts package) on one settled pack of
# the study scene: the same 5,000 spheres, material, walls, time step and skin, on 1 and 2
# cores, REPEATS (default 3) runs each. Prints one table (ms per step, particle-steps per
# second, the ratio, contacts per grain in each code, machine and date) and writes the raw rows
# (program, cores, repeat, ms_per_step) to WORKDIR/peers_cpu.csv.
#
#   bash bench/peers/liggghts.sh [WORKDIR] [STEPS]      (default build/peers, 4000 steps)
#
# Installs liggghts when missing (as root, apt). The pile is poured and settled once by
# hopper (cached in WORKDIR) and exported to LIGGGHTS with bench/peers/liggghts_deck.py.
set -euo pipefail
cd "$(dirname "$0")/../.."
work=${1:-build/peers}
steps=${2:-4000}
warmup=1000
repeats=${REPEATS:-3}
scene=input/flat_D3.yaml
mkdir -p "$work"
work=$(cd "$work" && pwd)
if ! command -v liggghts > /dev/null; then
    [[ $(id -u) -eq 0 ]] || { echo "liggghts is not installed: apt-get install liggghts (as root)"; exit 1; }
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq liggghts > /dev/null
fi
[[ -x build/hopper ]] || bash ci/build.sh > /dev/null
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
csv=$work/peers_cpu.csv
echo "program,cores,repeat,ms_per_step" > "$csv"
declare -A contacts
for r in $(seq 1 "$repeats"); do
    for cores in 1 2; do
        # hopper: OpenMP threads; the settling pile with friction, `steps` timed after `warmup`
        out=$(OMP_NUM_THREADS=$cores build/hopper bench --scene "$scene" --pile "$work/flat_D3.pile.h5" \
              --threads "$cores" --warmup "$warmup" --steps "$steps" --settling-only)
        row=$(grep "^| friction | $cores | settling" <<< "$out")
        us=$(awk -F'|' '{gsub(/ /, "", $8); print $8}' <<< "$row")
        contacts[hopper]=$(awk -F'|' '{gsub(/ /, "", $6); print $6}' <<< "$row")
        echo "hopper,$cores,$r,$(awk "BEGIN {print $us / 1000}")" >> "$csv"
        # LIGGGHTS: MPI ranks, the same pack
        [[ -f "$work/in.bench" ]] || python3 bench/peers/liggghts_deck.py "$work/flat_D3.pile.h5" "$scene" "$work" "$warmup" "$steps" > /dev/null
        mpirun -np "$cores" --oversubscribe liggghts -in "$work/in.bench" -log "$work/log.$cores.$r" -echo none -screen none
        loop=$(grep "^Loop time of" "$work/log.$cores.$r" | tail -n 1)
        seconds=$(awk '{print $4}' <<< "$loop")
        n=$(grep -E "^ *$((warmup + steps)) " "$work/log.$cores.$r" | tail -n 1)
        contacts[liggghts]=$(awk '{printf "%.2f", $3 / $2}' <<< "$n")
        echo "liggghts,$cores,$r,$(awk "BEGIN {print $seconds / $steps * 1000}")" >> "$csv"
    done
done
particles=$(grep -m1 -o "[0-9]* particles" <<< "$out" | head -n 1 | awk '{print $1}')
particles=${particles:-5000}
python3 - "$csv" "$particles" "${contacts[hopper]}" "${contacts[liggghts]}" "$steps" <<'EOF'
import csv, platform, subprocess, sys, time
path, n, c_h, c_l, steps = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4], sys.argv[5]
rows = list(csv.DictReader(open(path)))
cpu = subprocess.run(["sh", "-c", "grep -m1 'model name' /proc/cpuinfo | cut -d: -f2"], capture_output=True, text=True).stdout.strip()
print(f"# {cpu or platform.processor()}, {subprocess.run(['nproc'], capture_output=True, text=True).stdout.strip()} cores, {time.strftime('%Y-%m-%d')}; "
      f"{n} spheres of input/flat_D3.yaml settled, {steps} timed steps; contacts per grain: hopper {c_h}, LIGGGHTS {c_l}")
print("\n| cores | LIGGGHTS ms/step (min-max) | hopper ms/step (min-max) | hopper particle-steps/s | LIGGGHTS / hopper |")
print("|---|---|---|---|---|")
for cores in ("1", "2"):
    t = {p: sorted(float(r["ms_per_step"]) for r in rows if r["program"] == p and r["cores"] == cores) for p in ("liggghts", "hopper")}
    med = {p: v[len(v) // 2] for p, v in t.items()}
    print(f"| {cores} | {med['liggghts']:.3f} ({t['liggghts'][0]:.3f}-{t['liggghts'][-1]:.3f}) | "
          f"{med['hopper']:.3f} ({t['hopper'][0]:.3f}-{t['hopper'][-1]:.3f}) | {n / med['hopper'] * 1e3:.3e} | "
          f"{med['liggghts'] / med['hopper']:.2f} |")
EOF
echo "raw rows: $csv"
