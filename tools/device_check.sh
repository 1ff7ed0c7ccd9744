#!/usr/bin/env bash
# The GPU checks of the CUDA backend, in one go on a machine with a GPU (the device tool runs
# it from the repository root; logs go to $OUT, default ./device-out):
#   build (CUDA on, GPU tests required) -> backend tests -> a 200-replica ensemble of the
#   tiny hopper -> the benchmark tables -> compute-sanitizer memcheck and racecheck on the
#   short backend tests. Each step runs even if an earlier one failed; the summary is last.
# With BASELINE=file.tar (a `git archive` of an earlier commit) the step "baseline" builds that
# version beside this one and benchmarks it in the same run, for a side-by-side comparison;
# LANES="1 4 8" repeats the benchmark with each forced lane count of the force kernel, and
# MIN_BLOCKS="0 6" with the force kernel's register bound set to that many blocks per SM.
set -uo pipefail
OUT=${OUT:-device-out}
LOG=$(mktemp -d)  # every log; packed into $OUT/logs.tar.gz at the end (few files come back)
mkdir -p "$OUT"
STEPS=${STEPS:-build tests mpi ensemble study bench precision sanitizer profile}
BASELINE=${BASELINE:-}
LANES=${LANES:-}
MIN_BLOCKS=${MIN_BLOCKS:-}
summary=()
step() {  # name, time limit [s], command...
    local name=$1 limit=$2; shift 2
    [[ " $STEPS " == *" $name "* ]] || return 0
    local t0=$SECONDS
    timeout "$limit" "$@" > "$LOG/$name.log" 2>&1
    local rc=$?
    summary+=("$name: rc=$rc, $((SECONDS - t0)) s")
    tail -n 25 "$LOG/$name.log"
    tar -czf "$OUT/logs.tar.gz" -C "$LOG" .  # after every step: a cut-off run keeps its logs
}
card=$(nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader); echo "$card"
configure() {  # source dir, build dir, extra options
    cmake -S "$1" -B "$2" -G Ninja -DCMAKE_BUILD_TYPE=Release -DHOPPER_ENABLE_CUDA=ON \
        -DHOPPER_SKIP_GPU_TESTS=OFF "${@:3}"
}
if [[ -n "$BASELINE" && " $STEPS " == *" baseline "* ]]; then  # built alongside, 6 cores
    rm -rf /tmp/baseline-src && mkdir -p /tmp/baseline-src && tar -xf "$BASELINE" -C /tmp/baseline-src
    (configure /tmp/baseline-src /tmp/baseline-build && cmake --build /tmp/baseline-build -j 6 --target hopper) \
        > "$LOG/baseline-build.log" 2>&1 &
    baseline_pid=$!
fi
export -f configure
# MPI when the machine has it (the multi-rank GPU path), else without
step build 400 bash -c '(configure . build-gpu || configure . build-gpu -DHOPPER_ENABLE_MPI=OFF) &&
    cmake --build build-gpu -j 12'
step tests 150 bash -c 'OMP_NUM_THREADS=4 build-gpu/tests/backend_tests'
# the decomposition's GPU path: its tests on 1 and 2 ranks sharing the GPU, then a short
# hopper run (lattice pile, 10 ms settling, at most 20 ms discharge) over 2 ranks on the GPU against
# the same run on one CPU rank: the rows must be identical
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=2
sed -e 's/^  height: 16 d/  mode: lattice\n  height: 16 d/' -e 's/max_time: 0.3/max_time: 0.01/' \
    -e 's/time_limit: 1.0/time_limit: 0.02/' -e 's/clog_window: 0.1/clog_window: 0.005/' \
    input/test_tiny_hopper.yaml > /tmp/short_split.yaml
step mpi 300 bash -c 'set -e; for n in 1 2; do
      mpirun --oversubscribe -np $n build-gpu/tests/mpi_tests --gtest_filter="*Gpu*"; done
    build-gpu/hopper run /tmp/short_split.yaml --out /tmp/short_cpu.h5 --overwrite --quiet
    mpirun --oversubscribe -np 2 build-gpu/hopper run /tmp/short_split.yaml --backend cuda \
      --out /tmp/short_cuda2.h5 --overwrite
    python3 tools/compare_ensembles.py --a /tmp/short_cpu.h5 --b /tmp/short_cuda2.h5 \
      --names "cpu 1 rank" "cuda 2 ranks" || true'
step ensemble 120 bash -c 'build-gpu/hopper run input/test_tiny_hopper.yaml --backend cuda --replicas 200 \
    --out "$OUT/ensemble_cuda.h5" --overwrite --quiet'
# the smoke study in GPU replica pools against the same study on the CPU: identical rows
step study 300 bash -c 'build-gpu/hopper study input/studies/smoke.yaml --quiet --out /tmp/smoke_cpu.h5 &&
    build-gpu/hopper study input/studies/smoke.yaml --backend cuda --quiet --out /tmp/smoke_cuda.h5 &&
    python3 tools/compare_ensembles.py --a /tmp/smoke_cpu.h5 --b /tmp/smoke_cuda.h5 --names cpu cuda'
bench_args="--backend cuda --scene input/flat_D3.yaml --pile /tmp/flat_D3.pile.h5 --warmup 1000 --steps 2000"
export bench_args
# with the large single scenes: the 40,000-particle critical-angle hopper and a million-particle box
# (the CPU rows on every core of the machine, not the two of the MPI steps: nproc alone
# would answer OMP_NUM_THREADS)
# (LARGE="" leaves the large scenes out: their piles take minutes to settle on a fresh machine)
LARGE=${LARGE-input/critical_theta77_N40k.yaml input/box_1M.yaml}
export LARGE
step bench 420 bash -c 'OMP_NUM_THREADS=$(nproc --all) build-gpu/hopper bench $bench_args --replicas 1 8 64 256 1024 \
    ${LARGE:+--large $LARGE}'
# both GPU tables in each precision mode, from the same pile
step precision 300 bash -c 'build-gpu/hopper bench $bench_args --replicas 64 1024 --precisions double mixed float'
for lanes in $LANES; do
    STEPS="$STEPS bench-lanes$lanes"
    step "bench-lanes$lanes" 240 bash -c "HOPPER_CUDA_LANES=$lanes build-gpu/hopper bench \$bench_args --replicas 1 8 64 1024"
done
# MIN_BLOCKS="0 6": the force kernel built with __launch_bounds__(128, N) (0: unbounded) beside
# the default 5 (registers against warps in flight): its agreement with the CPU, then the bench
for mb in $MIN_BLOCKS; do
    STEPS="$STEPS minblocks$mb"
    # (the arithmetic is the same: only the benchmark, whose pile and steps are the default's)
    step "minblocks$mb" 300 bash -c "set -e; configure . build-gpu-mb$mb -DHOPPER_CUDA_FORCES_MIN_BLOCKS=$mb -DHOPPER_ENABLE_MPI=OFF
        cmake --build build-gpu-mb$mb -j 16 --target hopper
        build-gpu-mb$mb/hopper bench \$bench_args --replicas 1 8 64 1024"
done
if [[ -n "${baseline_pid:-}" ]]; then
    wait "$baseline_pid"; echo "baseline build rc=$?"
    step baseline 240 bash -c '/tmp/baseline-build/hopper bench $bench_args --replicas 1 8 64 1024'
fi
# racecheck is slow (it instruments every shared-memory access, CUB's sort included): fewer steps
step sanitizer 300 bash -c 'set -o pipefail
    HOPPER_TEST_STEPS=2000 compute-sanitizer --tool memcheck --error-exitcode 9 build-gpu/tests/backend_tests \
      --gtest_filter="*ShortRun*/cuda:*Stored*/cuda:*RoughFloor*/cuda" | tail -n 12 || exit 1
    HOPPER_TEST_STEPS=200 compute-sanitizer --tool racecheck --error-exitcode 9 build-gpu/tests/backend_tests \
      --gtest_filter="*ShortRun*/cuda" | tail -n 12'
# where one scene's step goes: kernel and graph-node times (nsys, when the machine has it)
if command -v nsys > /dev/null; then
    step profile 150 bash -c 'nsys profile --cuda-graph-trace=node -o /tmp/hopper-prof --force-overwrite true \
        build-gpu/hopper bench $bench_args --replicas 1 > /dev/null &&
        nsys stats --report cuda_gpu_kern_sum --report cuda_api_sum /tmp/hopper-prof.nsys-rep'
fi
{ echo "card: $card"; printf "%s\n" "${summary[@]}"; } | tee "$OUT/summary.txt"
