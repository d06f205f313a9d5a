#!/bin/sh
# Wall time of a parameter study against its CFD work after sharing divided by the cores
# used (issue 14: target within 5 %). The work is the sum of the recorded stage times that
# really ran: every stage of the shared stores in <work>/shared/, and the stages of each case
# in <work>/cases/ that were not copied from a store (a copied record is the store's, with
# its start time). Also printed: the longest chain (a case's stages, the shared ones
# included, run one after the other), below which no schedule can go, and the wall time
# against the larger of the two bounds.
#
# A study whose cases share their whole start (study_smoke: one mesh and init for both
# durations) cannot end before that start plus its longest case, with a core idle meanwhile:
# there the bound is the chain. study_smoke_alpha has a store per angle, which run side by
# side, so its bound is the work over the cores.
#
# Usage: benches/study.sh [SPEC...]   (default: pipelines/study_stub.yaml and, when OpenFOAM
#                                      is installed, pipelines/study_smoke.yaml and
#                                      pipelines/study_smoke_alpha.yaml; needs
#                                      `cargo build --release` and python3)
set -eu
top=$(cd "$(dirname "$0")/.." && pwd)
bin=${PIPELINE_BIN:-"$top/target/release/pipeline"}
if [ $# -eq 0 ]; then
    set -- "$top/pipelines/study_stub.yaml"
    if command -v blockMesh >/dev/null 2>&1; then
        set -- "$@" "$top/pipelines/study_smoke.yaml" "$top/pipelines/study_smoke_alpha.yaml"
    fi
fi
cores=$(nproc)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for spec in "$@"; do
    work="$tmp/$(basename "$spec" .yaml)"
    start=$(date +%s.%N)
    "$bin" run "$spec" --work-dir "$work" --quiet
    end=$(date +%s.%N)
    python3 - "$work" "$start" "$end" "$cores" "$(basename "$spec")" <<'PY'
import json, pathlib, sys
work, start, end, cores, name = pathlib.Path(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
def records(d):
    return json.loads((d / "manifest.json").read_text())["stages"]
stores = [records(d) for d in sorted((work / "shared").glob("*"))] if (work / "shared").exists() else []
copied = {(s, r["fingerprint"], r["started"]) for st in stores for s, r in st.items()}
work_s = sum(r.get("seconds", 0.0) for st in stores for r in st.values())
cases = sorted((work / "cases").glob("*"))
chain = 0.0
for c in cases:
    recs = records(c)
    chain = max(chain, sum(r.get("seconds", 0.0) for r in recs.values()))
    for s, r in recs.items():
        if (s, r["fingerprint"], r["started"]) not in copied:
            work_s += r.get("seconds", 0.0)
used = min(cores, len(cases))
wall = end - start
ideal = work_s / used
bound = max(ideal, chain)
print(f"{name}: {len(cases)} cases, {len(stores)} shared store(s); wall {wall:.2f} s, "
      f"work after sharing {work_s:.2f} s on {used} core(s) = {ideal:.2f} s; ratio {wall / ideal:.3f}; "
      f"longest chain {chain:.2f} s; wall / max(bounds) {wall / bound:.3f} "
      f"(the study's own time beyond it {wall - bound:.2f} s)")
PY
done
