#!/usr/bin/env bash
# Side-by-side throughput of the force parser and pandas.read_csv on the same large force.dat.
#
#   scripts/bench_forces.sh            # 512 MB files in a temp dir, removed afterwards
#   MB=600 KEEP=1 BENCH_DIR=/tmp/fb scripts/bench_forces.sh
#
# Needs python3 with pandas (pip install pandas). Writes two files of MB megabytes each:
# the parenthesised v1912 layout (what OpenFOAM on this machine writes) and the plain v2206+
# layout. On each, runs `cargo bench --bench force_parse -- --file F` (our reader through
# stitch_files, Fx Fy Fz kept, twice, then streaming with nothing kept), then pandas:
# the C engine on the plain file (pandas cannot split parentheses in C) and the python
# regex engine (foamlib's TableReader separator) on the parenthesised file. Both sides keep
# time + total force. Wall and CPU times are printed: the machine is shared, so CPU time is
# the fairer ratio. Compare the printed mean Fz to see both read the same numbers.
set -euo pipefail
cd "$(dirname "$0")/.."
MB=${MB:-512}
DIR=${BENCH_DIR:-$(mktemp -d)}
mkdir -p "$DIR/paren/0" "$DIR/plain/0"
cargo bench --bench force_parse --no-run
run() { cargo bench -q --bench force_parse -- "$@"; }
[ -s "$DIR/paren/0/force.dat" ] || run --mb "$MB" --out "$DIR/paren/0/force.dat" --generate-only
[ -s "$DIR/plain/0/force.dat" ] || run --mb "$MB" --plain --out "$DIR/plain/0/force.dat" --generate-only
echo "== parenthesised (v1912) =="
run --file "$DIR/paren/0/force.dat"
python3 scripts/bench_forces.py "$DIR/paren/0/force.dat" regex
echo "== plain (v2206+) =="
run --file "$DIR/plain/0/force.dat"
python3 scripts/bench_forces.py "$DIR/plain/0/force.dat" c
if [ "${KEEP:-0}" != 1 ]; then rm -rf "$DIR"; fi
