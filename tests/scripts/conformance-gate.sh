#!/bin/sh
# A CI step that gates a renderer on the resvg test suite.
#
#   tests/scripts/conformance-gate.sh HOST CORPUS BASELINE OUT PLUGIN [MORE HOST FLAGS...]
#
# The first run (no BASELINE file yet) records every test's verdict in BASELINE; commit that
# file. Every later run is judged against it: exit 0 when no test does worse, 3 when one does
# (each regression is named on stdout and in OUT/<run>/gate.csv), 1 on an error. After a
# change that makes tests pass, rerun with --save-baseline to record the new verdicts.
set -eu
host=$1 corpus=$2 baseline=$3 out=$4 plugin=$5
shift 5
if [ -f "$baseline" ]; then
    exec "$host" conformance --plugin "$plugin" --corpus "$corpus" --out "$out" \
        --baseline "$baseline" "$@"
else
    exec "$host" conformance --plugin "$plugin" --corpus "$corpus" --out "$out" \
        --save-baseline "$baseline" "$@"
fi
