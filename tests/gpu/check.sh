#!/usr/bin/env bash
# GPU check, for a machine with a real GPU: one command, under 8 minutes.
#
#   tests/gpu/check.sh [CORPUS]      (default ../shared/corpus/thesis, else assets/)
#
# Builds the workspace unless target/release already has the host and the GPU plugins, then
# runs resvg, wgpu-tess, vello and pathfinder on CORPUS (50 wet frames, `--monitor gpu=10hz`),
# writes everything under $OUT (default results/gpu-check), records the adapters, prints the
# Ghostscript Tiger's cold/dry/wet split per renderer, the Tiger on the GPU renderers with
# and without the workers' sandbox, and, when Nsight Systems (`nsys`) is
# installed, profiles one vello and one wgpu-tess job and prints the NVTX ranges it saw.
set -euo pipefail
cd "$(dirname "$0")/../.."

corpus=${1:-../shared/corpus/thesis}
[ -d "$corpus" ] || [ -f "$corpus" ] || corpus=assets
out=${OUT:-results/gpu-check}
mkdir -p "$out"
host=target/release/host

need=(host libvgpu_resvg.so libvgpu_wgpu_tess.so libvgpu_vello.so libvgpu_pathfinder.so)
for f in "${need[@]}"; do
  if [ ! -e "target/release/$f" ]; then
    echo "== building (target/release/$f is missing)"
    cargo build --release --workspace
    break
  fi
done

echo "== machine"
{ uname -a; nproc; nvidia-smi -L 2>/dev/null || echo "nvidia-smi: not found"; } | tee "$out/machine.txt"

echo "== plugins"
"$host" list | tee "$out/list.txt"

echo "== render suite on $corpus"
"$host" run --plugin resvg --plugin wgpu-tess --plugin vello --plugin pathfinder \
  --suite render --assets "$corpus" --frames 50 --monitor gpu=10hz --timeout 60 \
  --out "$out/runs" 2>&1 | tee "$out/run.log"
run_dir=$(ls -td "$out"/runs/*/ | head -1)

echo "== adapters (run.json)"
grep -o '"\(adapter\|backend\|driver\)": *"[^"]*"' "$run_dir/run.json" | sort -u | tee "$out/adapters.txt"

echo "== Tiger: cold, dry and wet per renderer (ms; dry/wet > 1 means prepare is the cost)"
awk -F'┆' '/Ghostscript_Tiger/ {
  gsub(/[│ ]/, "", $1); gsub(/ /, "", $3); gsub(/ /, "", $5); gsub(/ /, "", $6);
  split($7, w, " "); dry = $6 + 0; wet = w[1] + 0;
  printf "%-11s status %-4s cold %9s  dry %9s  wet %9s  dry/wet %s\n", $1, $3, $5, $6, w[1],
    (wet > 0 ? sprintf("%.1f", dry / wet) : "-")
}' "$out/run.log" | tee "$out/tiger.txt"

echo "== sandbox on a real GPU: the Tiger boxed and unconfined (status, wet ms)"
tiger_file="$corpus"
[ -d "$corpus" ] && tiger_file=$(find "$corpus" -name 'Ghostscript_Tiger.svg' | head -1)
if [ -n "$tiger_file" ]; then
  for mode in "" "--no-sandbox"; do
    "$host" $mode run --plugin wgpu-tess --plugin vello --plugin pathfinder --suite render \
      --assets "$tiger_file" --frames 30 --no-images --out "$out/sandbox-runs" 2>&1 |
      awk -F'┆' -v mode="${mode:-sandboxed}" '/Tiger/ {
        gsub(/[│ ]/, "", $1); gsub(/ /, "", $3); split($7, w, " ");
        printf "%-12s %-11s %-6s wet %s\n", mode, $1, $3, w[1] }' | tee -a "$out/sandbox.txt"
  done
  grep -ho '"sandbox":"[^"]*"' "$out"/sandbox-runs/*/measurements.jsonl | sort | uniq -c |
    tee -a "$out/sandbox.txt"
fi

if command -v nsys >/dev/null 2>&1; then
  echo "== NVTX ranges seen by Nsight Systems"
  tiger="$corpus"
  [ -d "$corpus" ] && tiger=$(find "$corpus" -name 'Ghostscript_Tiger.svg' | head -1)
  [ -n "$tiger" ] || tiger="$corpus"
  for p in vello wgpu-tess; do
    nsys profile --trace=nvtx --force-overwrite=true -o "$out/nsys-$p" \
      "$host" run --plugin "$p" --suite render --assets "$tiger" --frames 10 --dry 2 \
      --no-images --out "$out/nsys-runs" >/dev/null 2>&1 || echo "nsys profile of $p failed"
    nsys stats --report nvtx_sum --format csv "$out/nsys-$p.nsys-rep" 2>/dev/null \
      | head -12 | tee "$out/nvtx-$p.csv" || true
  done
else
  echo "== nsys not found: no NVTX evidence (install Nsight Systems to see the ranges)"
fi
echo "== results: $run_dir"
