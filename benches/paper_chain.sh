#!/bin/sh
# The paper case's OpenFOAM chain before and after issue 13, on the same machine, alternating
# (issue 13 point 4): "before" is pipelines/span_extension.yaml as it ran until then (serial,
# the full 2.2 s settle); "after" is the same spec with the settle criterion
# `settle: {max: 2.2, until: {lift_change: 1.0e-3, over: 0.2}}` and no `cfd.parallel` (the
# ranks chosen by the program: 2 on 2 cores). Printed per run and stage: wall time, time steps,
# seconds per step and PISO pressure solves per step (from the solver logs); then the ratio
# of the morph + settle wall times, after/before, per round.
#
# Usage: benches/paper_chain.sh [ROUNDS]   (default 1; each round runs before, then after;
#        needs `cargo build --release`, OpenFOAM and python3; a round takes ~15 min on 2 cores)
set -eu
top=$(cd "$(dirname "$0")/.." && pwd)
bin=${PIPELINE_BIN:-"$top/target/release/pipeline"}
rounds=${1:-1}
tmp=${BENCH_DIR:-$(mktemp -d)}
spec="$top/pipelines/span_extension.yaml"
sed 's/^  mesh: {preset: workstation}$/  mesh: {preset: workstation}\n  parallel: {np: 1}/' \
    "$spec" > "$tmp/before.yaml"
sed 's/settle: 2.2}/settle: {max: 2.2, until: {lift_change: 1.0e-3, over: 0.2}}}/' \
    "$spec" > "$tmp/after.yaml"
grep -q 'parallel: {np: 1}' "$tmp/before.yaml"
grep -q 'until:' "$tmp/after.yaml"
r=1
while [ "$r" -le "$rounds" ]; do
    for variant in before after; do
        work="$tmp/$variant.$r"
        rm -rf "$work"
        "$bin" run "$tmp/$variant.yaml" --work-dir "$work" --quiet
    done
    python3 - "$tmp" "$r" <<'PY'
import glob, json, re, sys
tmp, r = sys.argv[1], sys.argv[2]
walls = {}
for variant in ("before", "after"):
    work = f"{tmp}/{variant}.{r}"
    m = json.load(open(f"{work}/manifest.json"))["stages"]
    print(f"round {r} {variant}:")
    for stage in ("mesh", "init", "morph", "settle"):
        rec = m[stage]
        wall = rec.get("seconds") or 0.0
        logs = [l for l in rec.get("logs", []) if re.search(r"(simple|pimple)Foam", l)]
        text = "".join(open(l, errors="replace").read() for l in logs)
        steps = len(re.findall(r"^Time = ", text, re.M))
        solves = len(re.findall(r"Solving for p,", text))
        per = f"{wall / steps:.3f} s/step, {solves / steps:.1f} p solves/step" if steps else ""
        print(f"  {stage:7s} {wall:8.1f} s  {steps:5d} steps  {per}")
        walls[(variant, stage)] = wall
    settle = m["settle"].get("outputs", {}).get("settle") or {}
    if settle:
        print(f"  settle ended at {settle.get('end_time_s')} s (criterion met: {settle.get('criterion_met')})")
b = walls[("before", "morph")] + walls[("before", "settle")]
a = walls[("after", "morph")] + walls[("after", "settle")]
print(f"round {r}: morph + settle {b:.1f} s before, {a:.1f} s after: ratio after/before {a / b:.3f}")
PY
    r=$((r + 1))
done
