#!/usr/bin/env bash
# hopper's CPU backend against LIGGGHTS 3.8 (Debian's liggghts package) on one settled pack of
# the study scene: the same 5,000 spheres, material, walls, time step and skin, on 1 and 2
# cores, REPEATS (default 3) runs each. Prints one table (ms per step, particle-steps per
# second, the ratio, contacts per grain in each code, machine and date) and writes the raw rows
# (program, cores, repeat, ms_per_step; program hopper, liggghts or hopper-baseline) to
# WORKDIR/peers_cpu.csv.
#
#   bash bench/peers/liggghts.sh [WORKDIR] [STEPS]      (default build/peers, 4000 steps)
#
# Installs liggghts when missing (as root, apt). The pile is poured and settled once by
# hopper on all cores (cached in WORKDIR) and exported to LIGGGHTS with
# bench/peers/liggghts_deck.py (PYTHON, default python3, needs h5py and yaml). HOPPER (default
# build/hopper) names the binary timed; BASELINE=PATH times another hopper binary (an earlier
# build) in the same runs, for a side-by-side column.
set -euo pipefail
cd "$(dirname "$0")/../.."
work=${1:-build/peers}
steps=${2:-4000}
warmup=1000
repeats=${REPEATS:-3}
hopper=${HOPPER:-build/hopper}
python=${PYTHON:-python3}
baseline=${BASELINE:-}
scene=input/flat_D3.yaml
mkdir -p "$work"
work=$(cd "$work" && pwd)
if ! command -v liggghts > /dev/null; then
    [[ $(id -u) -eq 0 ]] || { echo "liggghts is not installed: apt-get install liggghts (as root)"; exit 1; }
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq liggghts > /dev/null
fi
[[ -x "$hopper" ]] || bash ci/build.sh > /dev/null
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
pile=$work/flat_D3.pile.h5
# the pile: poured and settled once, on every core
[[ -f "$pile" ]] || "$hopper" bench --scene "$scene" --pile "$pile" --warmup 0 --steps 1 --settling-only > /dev/null
# the same pack and the matching deck for LIGGGHTS
"$python" bench/peers/liggghts_deck.py "$pile" "$scene" "$work" "$warmup" "$steps" > /dev/null
time_hopper() {  # binary, cores: prints "us_per_step contacts_per_grain"
    local out row
    out=$(OMP_NUM_THREADS=$2 "$1" bench --scene "$scene" --pile "$pile" --threads "$2" --warmup "$warmup" \
          --steps "$steps" --settling-only)
    row=$(grep "^| friction | $2 | settling" <<< "$out")
    awk -F'|' '{gsub(/ /, "", $8); gsub(/ /, "", $6); print $8, $6}' <<< "$row"
}
csv=$work/peers_cpu.csv
echo "program,cores,repeat,ms_per_step" > "$csv"
declare -A contacts
for r in $(seq 1 "$repeats"); do
    for cores in 1 2; do
        # hopper: OpenMP threads; the settling pile with friction, `steps` timed after `warmup`
        read -r us contacts[hopper] < <(time_hopper "$hopper" "$cores")
        echo "hopper,$cores,$r,$(awk "BEGIN {print $us / 1000}")" >> "$csv"
        if [[ -n "$baseline" ]]; then
            read -r us _ < <(time_hopper "$baseline" "$cores")
            echo "hopper-baseline,$cores,$r,$(awk "BEGIN {print $us / 1000}")" >> "$csv"
        fi
        # LIGGGHTS: MPI ranks, the same pack
        mpirun -np "$cores" --oversubscribe liggghts -in "$work/in.bench" -log "$work/log.$cores.$r" -echo none -screen none
        loop=$(grep "^Loop time of" "$work/log.$cores.$r" | tail -n 1)
        seconds=$(awk '{print $4}' <<< "$loop")
        n=$(grep -E "^ *$((warmup + steps)) " "$work/log.$cores.$r" | tail -n 1)
        contacts[liggghts]=$(awk '{printf "%.2f", $3 / $2}' <<< "$n")
        echo "liggghts,$cores,$r,$(awk "BEGIN {print $seconds / $steps * 1000}")" >> "$csv"
    done
done
particles=$(awk '/ atoms$/ {print $1; exit}' "$work/pack.data")
"$python" - "$csv" "$particles" "${contacts[hopper]}" "${contacts[liggghts]}" "$steps" <<'EOF'
import csv, platform, subprocess, sys, time
path, n, c_h, c_l, steps = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4], sys.argv[5]
rows = list(csv.DictReader(open(path)))
cpu = subprocess.run(["sh", "-c", "grep -m1 'model name' /proc/cpuinfo | cut -d: -f2"], capture_output=True, text=True).stdout.strip()
print(f"# {cpu or platform.processor()}, {subprocess.run(['nproc'], capture_output=True, text=True).stdout.strip()} cores, {time.strftime('%Y-%m-%d')}; "
      f"{n} spheres of input/flat_D3.yaml settled, {steps} timed steps; contacts per grain: hopper {c_h}, LIGGGHTS {c_l}")
base = any(r["program"] == "hopper-baseline" for r in rows)
programs = ("liggghts", "hopper") + (("hopper-baseline",) if base else ())
print("\n| cores | LIGGGHTS ms/step (min-max) | hopper ms/step (min-max) | hopper particle-steps/s | LIGGGHTS / hopper |"
      + (" baseline ms/step (min-max) | baseline / hopper |" if base else ""))
print("|---|---|---|---|---|" + ("---|---|" if base else ""))
for cores in ("1", "2"):
    t = {p: sorted(float(r["ms_per_step"]) for r in rows if r["program"] == p and r["cores"] == cores) for p in programs}
    med = {p: v[len(v) // 2] for p, v in t.items()}
    cell = lambda p: f"{med[p]:.3f} ({t[p][0]:.3f}-{t[p][-1]:.3f})"
    line = (f"| {cores} | {cell('liggghts')} | {cell('hopper')} | {n / med['hopper'] * 1e3:.3e} | "
            f"{med['liggghts'] / med['hopper']:.2f} |")
    if base:
        line += f" {cell('hopper-baseline')} | {med['hopper-baseline'] / med['hopper']:.2f} |"
    print(line)
EOF
echo "raw rows: $csv"
