#!/usr/bin/env bash
# The bulk checks of validation.md C on the GPU, after tools/device_build.sh (the device
# tool runs it from the repository root; the runs of each part come back packed in
# $OUT/bulk-<part>.tar.gz.partNN, pieces of 15 MiB, since at most 8 files come back; join them
# with `cat bulk-<part>.tar.gz.part* | tar -xz`):
#   PARTS="repose-soft repose-stiff beverloo" bash tools/device_bulk.sh
#   SILO=input/beverloo_40d.yaml OUTLETS="5 6 8 10" FRACTION=0.75 PARTS=beverloo bash tools/device_bulk.sh
# repose-soft (V-16, the drained angle of repose, input/repose_D6.yaml): E x 0.01 with e = 0.8
#   for seeds 1..SEEDS (default 5) and e = 0.5 for seeds 1 and 2;
# repose-stiff: the study's stiffness, E x 1, seed 1 (the angle must not depend on E or e);
# beverloo (V-17, the silo SILO, default input/beverloo.yaml; input/beverloo_40d.yaml is
#   validation.md's 40 d silo): the outlets OUTLETS (default "10 8 7 6", in d), each run for
#   FRACTION (default 0.95) N / W with W the Beverloo rate (C = 0.58, k = 1.5, phi = 0.6), past
#   the 70 % of the mass the fit needs; 0.75 saves a fifth of the steps.
# Each run keeps only its stage snapshots (--stage-snapshots) and its discharge curve; then
# `tools/repose` and `tools/beverloo` read them here. WALL_MAX caps each run's wall time [s]
# (below the device tool's limit, so the archive is still made), and CHECKPOINT_EVERY (steps)
# writes <run>.checkpoint.h5 beside it and remakes the archive every minute, so a call cut
# short still brings back what `hopper run --restart` needs: unpack it into a folder, carry
# that, and name it in RESUME to continue each run it holds a checkpoint of.
set -uo pipefail
export LD_LIBRARY_PATH="$PWD/prebuilt/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"  # prebuilt binaries
OUT=${OUT:-device-out}
PARTS=${PARTS:-repose-soft repose-stiff beverloo}
SEEDS=${SEEDS:-5}
OUTLETS=${OUTLETS:-10 8 7 6}
SILO=${SILO:-input/beverloo.yaml}
FRACTION=${FRACTION:-0.95}
WALL_MAX=${WALL_MAX:-100000}
checkpoint=(); [[ -n "${CHECKPOINT_EVERY:-}" ]] && checkpoint=(--checkpoint-every "$CHECKPOINT_EVERY")
mkdir -p "$OUT"
log="$OUT/bulk.log"
nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader | tee -a "$log"
pack() {  # part: its runs in one archive, in pieces that each come back (at most 8 files)
    tar -czf "/tmp/bulk-$1.tar.gz" -C "/tmp/bulk/$1" --exclude='*.tmp' .
    # the pieces are cut inside $OUT, so that each mv below is a rename on one file system
    # (atomic; from /tmp, possibly another file system, mv copies): a call cut short mid-pack
    # still brings back a whole archive when it is one piece; then the old extra pieces go
    local staging="$OUT/.pieces-$1" piece keep=" "
    rm -rf "$staging" && mkdir -p "$staging"
    split -b 15M -d -a 2 "/tmp/bulk-$1.tar.gz" "$staging/bulk-$1.tar.gz.part"
    for piece in "$staging"/*; do keep+="$(basename "$piece") "; mv "$piece" "$OUT/"; done
    rmdir "$staging"
    for piece in "$OUT/bulk-$1.tar.gz.part"*; do
        [[ "$keep" == *" $(basename "$piece") "* ]] || rm -f "$piece"
    done
}
run() {  # part, name, scene, time limit [s]
    local t0=$SECONDS dir="/tmp/bulk/$1"
    mkdir -p "$dir"
    sed -i 's/^  snapshot_every: .*/  snapshot_every: 0/' "$3"  # the stage snapshots alone
    local start=(--overwrite)  # a fresh run, or the continuation of one cut short (RESUME)
    if [[ -n "${RESUME:-}" && -f "$RESUME/$2.checkpoint.h5" ]]; then
        cp "$RESUME/$2.h5" "$RESUME/$2.checkpoint.h5" "$dir/"  # the archive holds both from the start
        start=(--restart "$RESUME/$2.checkpoint.h5")
    fi
    timeout "$(( $4 < WALL_MAX ? $4 : WALL_MAX ))" build-gpu/hopper run "$3" --backend cuda \
        --out "$dir/$2.h5" "${start[@]}" --quiet --stage-snapshots "${checkpoint[@]}" > "$dir/$2.log" 2>&1 &
    local pid=$!
    # with checkpoints, the archive is also made every minute: a call cut short by the device
    # tool still brings back the last checkpoint and the results so far, for --restart
    local waited=0
    while kill -0 "$pid" 2> /dev/null; do
        sleep 1
        (( ++waited % 60 == 0 )) && [[ -n "${CHECKPOINT_EVERY:-}" ]] && pack "$1"
    done
    wait "$pid"
    echo "$2: rc=$? after $((SECONDS - t0)) s: $(grep -v '^warning' "$dir/$2.log" | tail -n 2 | tr '\n' ' ')" | tee -a "$log"
    pack "$1"  # rewritten as soon as a run ends
}
repose_variant() {  # seed, restitution, stiffness scale -> scene file
    local f="/tmp/repose_s$1_e$2_E$3.yaml"
    sed -e "s/^  restitution: 0.8/  restitution: $2\nyoung_modulus_scale: $3/" -e "s/^  seed: 1/  seed: $1/" \
        input/repose_D6.yaml > "$f"
    echo "$f"
}
for part in $PARTS; do
    case $part in
        repose-soft)
            for s in $(seq 1 "$SEEDS"); do run "$part" "repose_s${s}_e0.8_E0.01" "$(repose_variant "$s" 0.8 0.01)" 120; done
            for s in 1 2; do run "$part" "repose_s${s}_e0.5_E0.01" "$(repose_variant "$s" 0.5 0.01)" 120; done ;;
        repose-stiff)
            run "$part" repose_s1_e0.8_E1 "$(repose_variant 1 0.8 1)" 300 ;;
        beverloo)
            silo=$(basename "$SILO" .yaml)
            count=$(sed -n 's/^  count: \([0-9]*\).*/\1/p' "$SILO")
            for D in $OUTLETS; do
                # FRACTION N / W_Beverloo: W = 0.58 * 0.6 * (6 / pi d^3) sqrt(g) ((D - 1.5) d)^2.5
                limit=$(python3 -c "print(round($FRACTION * $count / (65.8 * ($D - 1.5) ** 2.5), 2))")
                sed -e "s/^  orifice_diameter: 6 d/  orifice_diameter: $D d/" \
                    -e "s/^  time_limit: 4.0 .*/  time_limit: $limit/" "$SILO" > "/tmp/${silo}_D$D.yaml"
                # the wall-time limit: about 40 us per step of 3.2 us per 30,000 particles, twice over
                wall=$(python3 -c "print(int(60 + 2 * ($limit + 0.5) / 3.2e-6 * 40e-6 * $count / 30000))")
                run "$part" "${silo}_D$D" "/tmp/${silo}_D$D.yaml" "$wall"
            done ;;
        *) echo "unknown part $part" | tee -a "$log" ;;
    esac
done
ls -la "$OUT"
