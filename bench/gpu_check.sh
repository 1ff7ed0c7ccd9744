#!/usr/bin/env bash
# Builds, tests and benchmarks hopper on a machine with an NVIDIA GPU (a workstation, a cluster
# node, a batch job), every log in LOGDIR:
#
#   bash bench/gpu_check.sh LOGDIR [STEP ...]      steps: build test bench profile (default:
#                                                   build test bench)
#
#   build    CMake with the CUDA backend and its GPU tests, for the card's own architecture
#            (CUDA_ARCH overrides, e.g. "80;90"), into BUILD (default build-gpu)
#   test     ctest -L gpu: the CUDA backend tests against the CPU, the GPU pool's study rows
#            against the CPU's, the decomposition's GPU path on 2 ranks sharing the GPU, a
#            2-rank GPU run against one CPU rank, compute-sanitizer memcheck and racecheck
#   bench    hopper bench --backend cuda: one scene, then the replica pool at R = 1 ... 1024,
#            and with LARGE="input/critical_theta77_N40k.yaml input/box_1M.yaml" large scenes
#   profile  the DRAM bytes and occupancy of the step kernels (Nsight Compute, when installed)
#
# BASELINE=REV (a git revision) builds that version beside this one and benchmarks it in the
# same run, for a side-by-side table on the same card. Each step runs even when an earlier one
# failed; LOGDIR/summary.txt lists the card and each step's exit status and time.
set -uo pipefail
LOGDIR=${1:?usage: bash bench/gpu_check.sh LOGDIR [build test bench profile]}
shift
STEPS=${*:-build test bench}
BUILD=${BUILD:-build-gpu}
cd "$(dirname "$0")/.."
mkdir -p "$LOGDIR"
summary=()
step() {  # name, time limit [s], command...
    local name=$1 limit=$2
    shift 2
    [[ " $STEPS " == *" $name "* ]] || return 0
    local t0=$SECONDS
    timeout "$limit" "$@" > "$LOGDIR/$name.log" 2>&1
    local rc=$?
    summary+=("$name: exit $rc, $((SECONDS - t0)) s")
    tail -n 20 "$LOGDIR/$name.log"
}
card=$(nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader 2>&1 | head -n 1)
arch=${CUDA_ARCH:-$(nvidia-smi --query-gpu=compute_cap --format=csv,noheader 2>/dev/null | head -n 1 | tr -d .)}
echo "card: $card (architecture ${arch:-unknown})"
configure() {  # source dir, build dir
    cmake -S "$1" -B "$2" -G Ninja -DCMAKE_BUILD_TYPE=Release -DHOPPER_ENABLE_CUDA=ON \
        -DHOPPER_SKIP_GPU_TESTS=OFF ${arch:+-DCMAKE_CUDA_ARCHITECTURES="$arch"}
}
export -f configure
export arch
step build 900 bash -c "configure . '$BUILD' && cmake --build '$BUILD' -j $(nproc)"
step test 1200 ctest --test-dir "$BUILD" -L gpu --output-on-failure --timeout 600
pile=$BUILD/flat_D3.pile.h5
bench_args=(--backend cuda --scene input/flat_D3.yaml --pile "$pile" --warmup 1000 --steps 2000)
step bench 900 "$BUILD/hopper" bench "${bench_args[@]}" --replicas 1 8 64 256 1024 ${LARGE:+--large $LARGE}
if [[ -n "${BASELINE:-}" && " $STEPS " == *" bench "* ]]; then
    base=$BUILD-baseline
    rm -rf "$base-src" && git worktree add -f "$base-src" "$BASELINE" > /dev/null 2>&1
    STEPS="$STEPS baseline"
    step baseline 1500 bash -c "configure '$base-src' '$base' && cmake --build '$base' -j $(nproc) --target hopper &&
        '$base/hopper' bench ${bench_args[*]} --replicas 1 8 64 256 1024"
    git worktree remove --force "$base-src" > /dev/null 2>&1
fi
if command -v ncu > /dev/null; then
    # Nsight Compute does not profile the nodes of graphs with conditional nodes: the same
    # kernels launched one by one (HOPPER_CUDA_GRAPHS=0), a few steps of a 64-replica pool
    step profile 600 env HOPPER_CUDA_GRAPHS=0 ncu --kernel-name regex:'forces|kick_drift' --launch-skip 2500 \
        --launch-count 4 --metrics gpu__time_duration.sum,dram__bytes_read.sum,dram__bytes_write.sum,dram__throughput.avg.pct_of_peak_sustained_elapsed,sm__warps_active.avg.pct_of_peak_sustained_active,launch__registers_per_thread,launch__occupancy_limit_registers \
        "$BUILD/hopper" bench "${bench_args[@]}" --warmup 100 --steps 200 --discharge-lead 10 --replicas 64
fi
{ echo "card: $card"; printf "%s\n" "${summary[@]}"; } | tee "$LOGDIR/summary.txt"
