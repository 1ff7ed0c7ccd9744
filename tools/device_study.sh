#!/usr/bin/env bash
# A study on the device machine, continued across calls (the device tool runs it from the
# repository root; what is under $OUT comes back):
#   STUDY=input/studies/flat_orifice_200.yaml MINUTES=8 POOL=32 bash tools/device_study.sh
# builds (CUDA, Release) into build-gpu/ and runs `hopper study` on the GPU for MINUTES (or
# LIMIT_S seconds) with its files in build-gpu/study/ (kept while the machine stays warm);
# SIGTERM then saves the replicas in flight there (`<results>.rank0.inflight.h5`) and the next
# call on the same machine continues them. With DRAIN=1 the time is a wall-time budget the pool
# drains towards (for the last call of a lease). The results file and its journal are copied
# to $OUT after each call; when the machine was given back in between, a results file carried
# in `carried/` (carry it with the call), else the committed bench/results/<study>.h5, is the
# starting point, with the replicas in flight of its last call when they came back in pieces
# (carried/<study>.h5.rank0.inflight.partNN; else they start again with the same seeds). Then
# it prints the progress (and with REPORT=1 makes the figures; with TESTS=1 it runs the CUDA
# backend tests before the study).
set -uo pipefail
OUT=${OUT:-device-out}
STUDY=${STUDY:?name the study file}
MINUTES=${MINUTES:-8}
POOL=${POOL:-32}
name=$(basename "$STUDY" .yaml)
work=build-gpu/study
mkdir -p "$OUT" "$work"
log="$OUT/progress.log"  # the card, then the study's progress (few files come back: at most 8)
nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader | tee "$log"
# the carried prebuilt/ binaries when they match these sources, else a CMake build
bash tools/device_build.sh 2>&1 | tee -a "$log" || { cp /tmp/build.log "$OUT/" 2> /dev/null; exit 1; }
export LD_LIBRARY_PATH="$PWD/prebuilt/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
# TESTS=1: the CUDA backend tests first (after a change to the engine or its saved image)
if [[ -n "${TESTS:-}" ]]; then
    build-gpu/tests/backend_tests --gtest_filter='*/cuda' 2>&1 | tail -n 30 | tee -a "$log"
fi
inflight="$work/$name.h5.rank0.inflight.h5"
if [[ ! -f "$work/$name.h5" ]]; then  # a fresh machine: start from the newest rows we have
    if [[ -f carried/"$name".h5 ]]; then
        for f in carried/"$name".h5 carried/"$name".h5.rank0.journal; do
            [[ -f "$f" ]] && cp "$f" "$work/"
        done
        # the replicas in flight of the last call of an earlier lease, in pieces
        parts=(carried/"$name".h5.rank0.inflight.part*)
        [[ -f "${parts[0]}" ]] && cat "${parts[@]}" > "$inflight" && echo "replicas in flight carried in"
    elif [[ -f bench/results/"$name".h5 ]]; then  # the committed rows of earlier sessions
        cp bench/results/"$name".h5 "$work/"
    fi
fi
t0=$SECONDS
budget=${LIMIT_S:-$((MINUTES * 60))}
# DRAIN=1 for the last call of a lease (its replicas in flight would be lost with the machine):
# the pool drains before the budget ends. Otherwise the pool stays full and the replicas in
# flight are saved for the next call on the same machine (draining would waste its slots).
drain=(); [[ -n "${DRAIN:-}" ]] && drain=(--wall-time "$budget")
timeout -s TERM -k 60 "$budget" build-gpu/hopper study "$STUDY" --backend cuda \
    --pool-size "$POOL" --out "$work/$name.h5" --progress-every 60 "${drain[@]}" \
    2>> "$log"
echo "hopper study: rc=$? after $((SECONDS - t0)) s (0: done, 4: suspended; run again to continue)"
tail -n 12 "$log"
ls -la "$work"
for f in "$work/$name.h5" "$work/$name.h5.rank0.journal"; do [[ -f "$f" ]] && cp "$f" "$OUT/"; done
# the saved replicas in flight come back in pieces of 15 MiB when they fit (4 pieces); carry
# them in carried/ to continue them on the next lease
if [[ -f "$inflight" ]]; then
    if (( $(stat -c %s "$inflight") <= 4 * 15 * 1024 * 1024 )); then
        split -b 15M -d -a 2 "$inflight" "$OUT/$name.h5.rank0.inflight.part"
    else
        echo "the replicas in flight ($(stat -c %s "$inflight") bytes) are too large to come back; a smaller POOL fits"
    fi
fi
if [[ -n "${REPORT:-}" ]]; then  # the figures (also made here from the rows brought back)
    python3 tools/report "$OUT/$name.h5" --out "$OUT/figures" --bootstrap 200 > /dev/null 2>&1 &&
        tar -czf "$OUT/figures.tar.gz" -C "$OUT" figures && rm -rf "$OUT/figures"
fi
ls -la "$OUT"
