#!/usr/bin/env bash
# Screenshots of a report.html in headless Chromium, as a user opens it at 1400 px wide:
#   tests/scripts/screenshots.sh RUN_DIR [OUT_DIR] [HEIGHT]
# writes OUT_DIR/<run>-first.png (the first screen, 1400 x 1000) and OUT_DIR/<run>-page.png
# (1400 x HEIGHT, default 20000: the whole page of a main job; the rest stays white).
# Needs chromium (Debian: apt-get install chromium) or google-chrome.
set -euo pipefail
run=${1:?usage: screenshots.sh RUN_DIR [OUT_DIR] [HEIGHT]}
out=${2:-$run}
height=${3:-20000}
report=$(cd "$run" && pwd)/report.html
[ -f "$report" ] || { echo "screenshots.sh: $report not found" >&2; exit 2; }
browser=""
for b in chromium chromium-browser google-chrome; do
  if command -v "$b" >/dev/null; then browser=$b; break; fi
done
[ -n "$browser" ] || { echo "screenshots.sh: no chromium or google-chrome on PATH" >&2; exit 2; }
mkdir -p "$out"
name=$(basename "$(cd "$run" && pwd)")
shoot() {
  "$browser" --headless=new --no-sandbox --disable-gpu --hide-scrollbars \
    --window-size="$1" --screenshot="$2" "file://$report" >/dev/null 2>&1
  echo "$2"
}
shoot 1400,1000 "$out/$name-first.png"
shoot "1400,$height" "$out/$name-page.png"
