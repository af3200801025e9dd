#!/usr/bin/env bash
# Builds the renderers that need system packages (plugins/*/plugin.conf: cairo, librsvg,
# qpainter, thorvg, blend2d) into the drop-in folder plugins/, exactly as a third-party author builds
# one: C and C++ with the compiler and pkg-config, Rust crates with cargo. A plugin whose
# packages are missing is skipped with the apt line that installs them; the exit code is 1
# when any was skipped, so CI notices.
#
#   host/contrib/build-system-plugins.sh          # every plugin
#   host/contrib/build-system-plugins.sh cairo    # just these
set -uo pipefail
cd "$(dirname "$0")/../.."
status=0
for conf in plugins/*/plugin.conf; do
  dir=$(dirname "$conf")
  get() { sed -n "s/^$1 *= *//p" "$conf" | head -1; }
  name=$(get name)
  if [ $# -gt 0 ] && [[ " $* " != *" $name "* ]]; then continue; fi
  if [ "$(get language)" = "rust" ]; then
    # A crate of its own (its own [workspace] and Cargo.lock), built with cargo.
    if CARGO_TARGET_DIR=target/system-plugins cargo build --release --quiet \
        --manifest-path "$dir/Cargo.toml"; then
      cp "target/system-plugins/release/libvgpu_$name.so" "plugins/libvgpu_$name.so"
      echo "built $name: plugins/libvgpu_$name.so"
    else
      echo "failed $name (does it have its packages? apt-get install -y $(get apt))"
      status=1
    fi
    continue
  fi
  sources=$(get sources)
  pkgs=$(get pkg-config)
  apt=$(get apt)
  flags=$(get flags)
  if [ "$(get language)" = "c++" ]; then compiler=${CXX:-c++}; else compiler=${CC:-cc}; fi
  if ! command -v pkg-config >/dev/null || ! pkg-config --exists $pkgs; then
    echo "skipped $name: needs $pkgs (apt-get install -y $apt)"
    status=1
    continue
  fi
  out="plugins/libvgpu_$name.so"
  srcs=()
  for s in $sources; do srcs+=("$dir/$s"); done
  # shellcheck disable=SC2046
  if "$compiler" -shared -fPIC -O2 -Wall -Werror $flags -I plugin-api/include "${srcs[@]}" \
      $(pkg-config --cflags --libs $pkgs) -Wl,--no-undefined -o "$out"; then
    echo "built $name: $out"
  else
    echo "failed $name"
    status=1
  fi
done
exit $status
