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
# starting point, and the replicas that were in flight start again with the same seeds. Then
# it prints the progress (and with REPORT=1 makes the figures).
set -uo pipefail
OUT=${OUT:-device-out}
STUDY=${STUDY:?name the study file}
MINUTES=${MINUTES:-8}
POOL=${POOL:-32}
name=$(basename "$STUDY" .yaml)
work=build-gpu/study
mkdir -p "$OUT" "$work"
nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader | tee "$OUT/card.txt"
# a build folder already configured (by tools/device_check.sh in the same call) is reused
[[ -f build-gpu/CMakeCache.txt ]] || cmake -S . -B build-gpu -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DDEM_ENABLE_CUDA=ON -DDEM_SKIP_GPU_TESTS=OFF > "$OUT/build.log" 2>&1
cmake --build build-gpu -j 16 --target hopper >> "$OUT/build.log" 2>&1 || { tail -30 "$OUT/build.log"; exit 1; }
if [[ ! -f "$work/$name.h5" ]]; then  # a fresh machine: start from the newest rows we have
    if [[ -f carried/"$name".h5 ]]; then
        for f in carried/"$name".h5 carried/"$name".h5.rank0.journal; do
            [[ -f "$f" ]] && cp "$f" "$work/"
        done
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
    2> "$OUT/progress.log"
echo "hopper study: rc=$? after $((SECONDS - t0)) s (0: done, 4: suspended; run again to continue)"
tail -n 12 "$OUT/progress.log"
ls -la "$work"
for f in "$work/$name.h5" "$work/$name.h5.rank0.journal"; do [[ -f "$f" ]] && cp "$f" "$OUT/"; done
if [[ -n "${REPORT:-}" ]]; then  # the figures (also made here from the rows brought back)
    python3 tools/report "$OUT/$name.h5" --out "$OUT/figures" --bootstrap 200 > /dev/null 2>&1 &&
        tar -czf "$OUT/figures.tar.gz" -C "$OUT" figures && rm -rf "$OUT/figures"
fi
ls -la "$OUT"
