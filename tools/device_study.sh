#!/usr/bin/env bash
# A study on the device machine, resumable across calls (the device tool runs it from the
# repository root; what is under $OUT comes back):
#   STUDY=input/studies/flat_orifice_200.yaml MINUTES=8 bash tools/device_study.sh
# builds (CUDA, Release), copies an earlier results file and journal from `carried/` into $OUT
# if present (carry them with the call to continue a study), runs `hopper study` on the GPU
# into $OUT and stops it with SIGKILL after MINUTES (the results file stays readable and every
# finished row is in it or in the journal), then prints the progress and the report.
set -uo pipefail
OUT=${OUT:-device-out}
STUDY=${STUDY:?name the study file}
MINUTES=${MINUTES:-8}
name=$(basename "$STUDY" .yaml)
mkdir -p "$OUT"
nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader | tee "$OUT/card.txt"
cmake -S . -B build-gpu -G Ninja -DCMAKE_BUILD_TYPE=Release -DDEM_ENABLE_CUDA=ON \
    -DDEM_SKIP_GPU_TESTS=OFF -DDEM_ENABLE_MPI=OFF > "$OUT/build.log" 2>&1 &&
    cmake --build build-gpu -j 16 --target hopper >> "$OUT/build.log" 2>&1 || { tail -30 "$OUT/build.log"; exit 1; }
for f in carried/"$name".h5 carried/"$name".h5.rank0.journal; do
    [[ -f "$f" ]] && cp "$f" "$OUT/"
done
t0=$SECONDS
timeout -s KILL "$((MINUTES * 60))" build-gpu/hopper study "$STUDY" --backend cuda \
    --out "$OUT/$name.h5" --progress-every 60 2> "$OUT/progress.log"
echo "hopper study: rc=$? after $((SECONDS - t0)) s (137 = stopped by the time limit; resume it)"
tail -n 12 "$OUT/progress.log"
python3 tools/report "$OUT/$name.h5" --out "$OUT/figures" --bootstrap 200 > /dev/null 2>&1 &&
    tar -czf "$OUT/figures.tar.gz" -C "$OUT" figures && rm -rf "$OUT/figures"
ls -la "$OUT"
