#!/usr/bin/env bash
# Thread scaling on a many-core machine (docs/performance.md). That machine has no network,
# so the binaries are built here and carried there:
#   benches/device.sh build        # here: the criterion bench `step`, the `mps` binary and the
#                                  # `scaling` example, stripped, to target/device/
#   benches/device.sh run [DIR]    # there, for each thread count: the thesis case end to end, a
#                                  # developed-flow step at N ≈ 10⁵ (`scaling 0.001166 0.01 10`), then
#                                  # the bench; the report goes to DIR/scaling.txt (DIR: $OUT, else
#                                  # target/device)
# With the device tool: run `benches/device.sh run` with carry = ["target/device"].
# Defaults (override by environment): MPS_BENCH_THREADS=1,2,4,8,16, MPS_BENCH_SIZES=2d:1e5,3d:1e5,
# MPS_BENCH_SOLVERS=cg-multigrid (about 7 minutes on 16 cores, the bench 5 of them; add 2d:1e6 for
# the largest size). MPS_DEVICE_PARTS=thesis,flow,bench picks the parts.
set -euo pipefail
cd "$(dirname "$0")/.."
case "${1:-}" in
  build)
    executable=$(cargo bench --bench step --no-run --message-format=json 2>/dev/null |
      python3 -c 'import json, sys
for line in sys.stdin:
    m = json.loads(line)
    if m.get("reason") == "compiler-artifact" and m["target"]["name"] == "step" and m.get("executable"):
        print(m["executable"])')
    cargo build --release -q --bin mps --example scaling
    mkdir -p target/device
    cp "$executable" target/device/step
    cp target/release/mps target/release/examples/scaling target/device/
    strip target/device/step target/device/mps target/device/scaling
    du -h target/device/step target/device/mps target/device/scaling
    ;;
  run)
    dir=${2:-${OUT:-target/device}}
    mkdir -p "$dir"
    threads=${MPS_BENCH_THREADS:-1,2,4,8,16}
    parts=${MPS_DEVICE_PARTS:-thesis,flow,bench}
    frames=$(mktemp -d)
    {
      echo "# $(date -u +%FT%TZ) on $(nproc) cores: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2)"
      for t in ${threads//,/ }; do
        if [[ $parts == *thesis* ]]; then
          echo "## thesis case, $t threads"
          ./target/device/mps cases/dam_break_2d.toml --threads "$t" --output "$frames" 2>&1 |
            grep -E "finished|CG iterations|stages|peak"
        fi
        if [[ $parts == *flow* ]]; then
          echo "## developed flow at N = 99 164, $t threads"
          ./target/device/scaling 0.001166 0.01 10 "$t" 2>&1
        fi
      done
      if [[ $parts == *bench* ]]; then
        MPS_BENCH_THREADS=$threads \
          MPS_BENCH_SIZES=${MPS_BENCH_SIZES:-2d:1e5,3d:1e5} \
          MPS_BENCH_SOLVERS=${MPS_BENCH_SOLVERS:-cg-multigrid} \
          ./target/device/step --bench 2>&1
      fi
    } | tee "$dir/scaling.txt"
    rm -rf "$frames"
    ;;
  *)
    echo "usage: benches/device.sh build | run [DIR]" >&2
    exit 2
    ;;
esac
