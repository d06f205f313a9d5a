#!/bin/sh
# Overhead of the pipeline supervisor (src/engine/runner, with the OpenFOAM log watcher of
# src/cfd/foam/log.rs) against a plain shell, on real OpenFOAM.
#
# Usage:
#   benches/supervisor.sh [RUNS] [STEPS]       benchmark (default 5 runs, 3000 icoFoam steps)
#   benches/supervisor.sh write-case DIR [STEPS] [NX]
#                                              only write the cavity case (used by the tests)
#
# What it does: writes a small lid-driven cavity case (blockMesh + icoFoam, 20x20 cells,
# dt 0.005, STEPS steps, every step prints ~10 log lines: Courant, Time, residuals,
# ExecutionTime), then alternately runs the same two commands
#   (a) from the shell:    blockMesh > log 2>&1; icoFoam > log 2>&1
#   (b) supervised:        <target>/release/examples/supervise CASE LOGDIR blockMesh icoFoam
# (each in a fresh copy of the case, outside the timed region), and prints the wall times,
# their medians, the ratio of the medians and the median of the per-pair ratios (each pair runs
# back to back, so it sees about the same machine load), target: within 1 %, and the supervisor's own
# CPU time (getrusage of the supervise process) against its children's, which is insensitive to
# other load on the machine.
#
# Requires: OpenFOAM at /usr/bin (Debian v1912), and the release example:
#   cargo build --release --example supervise
# found in $CARGO_TARGET_DIR (default: target/), or named by SUPERVISE=path/to/supervise (to
# compare two builds).
#
# Results on the team's 2-vCPU VM (2026-12-14, 4000 steps = 44 000 log lines per run, the
# machine shared with other CPU-bound jobs at load 4-6, so wall times scatter by +-30 %):
#   supervisor CPU / solver CPU: 0.80-0.85 % (0.011 s vs 1.3 s; 0.002 s of it is start-up,
#     ~0.1 us per scanned line: 2.2 M lines in 0.22 s)
#   wall, median per-pair ratio supervised/shell: 0.995 (15 pairs), 1.098 (11 pairs);
#   wall, ratio of the medians: 1.033, 0.908, 1.015 -- noise, not overhead, at that load.
# This cavity prints ~34 000 lines per solver CPU-second, the worst case; the real morph
# (pimpleFoam, 6.8k-118k cells) prints ~20 lines per 0.05-0.9 s step.
set -eu

write_case() {
    dir=$1; steps=${2:-3000}; nx=${3:-20}
    end=$(awk "BEGIN { printf \"%g\", $steps * 0.005 }")
    mkdir -p "$dir/system" "$dir/constant" "$dir/0"
    hdr() { printf 'FoamFile\n{\n    version 2.0;\n    format ascii;\n    class %s;\n    object %s;\n}\n' "$1" "$2"; }
    { hdr dictionary blockMeshDict; cat <<EOT
convertToMeters 0.1;
vertices ((0 0 0) (1 0 0) (1 1 0) (0 1 0) (0 0 0.1) (1 0 0.1) (1 1 0.1) (0 1 0.1));
blocks (hex (0 1 2 3 4 5 6 7) ($nx $nx 1) simpleGrading (1 1 1));
edges ();
boundary
(
    movingWall { type wall; faces ((3 7 6 2)); }
    fixedWalls { type wall; faces ((0 4 7 3) (2 6 5 1) (1 5 4 0)); }
    frontAndBack { type empty; faces ((0 3 2 1) (4 5 6 7)); }
);
mergePatchPairs ();
EOT
    } > "$dir/system/blockMeshDict"
    { hdr dictionary controlDict; cat <<EOT
application icoFoam;
startFrom latestTime;
startTime 0;
stopAt endTime;
endTime $end;
deltaT 0.005;
writeControl timeStep;
writeInterval 1000;
purgeWrite 0;
writeFormat ascii;
writePrecision 6;
writeCompression off;
timeFormat general;
timePrecision 6;
runTimeModifiable false;
OptimisationSwitches { stopAtWriteNowSignal 10; }
EOT
    } > "$dir/system/controlDict"
    { hdr dictionary fvSchemes; cat <<'EOT'
ddtSchemes { default Euler; }
gradSchemes { default Gauss linear; }
divSchemes { default none; div(phi,U) Gauss linear; }
laplacianSchemes { default Gauss linear corrected; }
interpolationSchemes { default linear; }
snGradSchemes { default corrected; }
EOT
    } > "$dir/system/fvSchemes"
    { hdr dictionary fvSolution; cat <<'EOT'
solvers
{
    p { solver PCG; preconditioner DIC; tolerance 1e-06; relTol 0.05; }
    pFinal { $p; relTol 0; }
    U { solver smoothSolver; smoother symGaussSeidel; tolerance 1e-05; relTol 0; }
}
PISO { nCorrectors 2; nNonOrthogonalCorrectors 0; pRefCell 0; pRefValue 0; }
EOT
    } > "$dir/system/fvSolution"
    { hdr dictionary transportProperties; echo 'nu [0 2 -1 0 0 0 0] 0.01;'; } > "$dir/constant/transportProperties"
    { hdr volVectorField U; cat <<'EOT'
dimensions [0 1 -1 0 0 0 0];
internalField uniform (0 0 0);
boundaryField
{
    movingWall { type fixedValue; value uniform (1 0 0); }
    fixedWalls { type noSlip; }
    frontAndBack { type empty; }
}
EOT
    } > "$dir/0/U"
    { hdr volScalarField p; cat <<'EOT'
dimensions [0 2 -2 0 0 0 0];
internalField uniform 0;
boundaryField
{
    movingWall { type zeroGradient; }
    fixedWalls { type zeroGradient; }
    frontAndBack { type empty; }
}
EOT
    } > "$dir/0/p"
}

if [ "${1:-}" = write-case ]; then
    write_case "$2" "${3:-3000}" "${4:-20}"
    exit 0
fi

runs=${1:-5}
steps=${2:-3000}
here=$(cd "$(dirname "$0")/.." && pwd)
sup=${SUPERVISE:-${CARGO_TARGET_DIR:-$here/target}/release/examples/supervise}
[ -x "$sup" ] || { echo "missing $sup: run cargo build --release --example supervise" >&2; exit 2; }
command -v icoFoam >/dev/null || { echo "OpenFOAM (icoFoam) not found" >&2; exit 2; }
export WM_PROJECT_DIR=/usr/share/openfoam
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

now() { date +%s.%N; }
shell_times=""
sup_times=""
sup_cpu=""
kid_cpu=""
pair_ratios=""
last_shell=1
last_sup=1
i=1
while [ "$i" -le "$runs" ]; do
    # ABBA order (shell first on odd runs, supervised first on even ones) cancels load drift.
    if [ $((i % 2)) -eq 1 ]; then order="shell sup"; else order="sup shell"; fi
    for mode in $order; do
        c=$tmp/$mode$i
        write_case "$c" "$steps"
        t0=$(now)
        if [ $mode = shell ]; then
            (cd "$c" && blockMesh > log.blockMesh 2>&1 && icoFoam > log.icoFoam 2>&1)
        else
            "$sup" "$c" "$c/log" blockMesh icoFoam 2> "$tmp/sup.err"
            cpu=$(sed -n 's/^supervisor CPU \([0-9.]*\) s.*children CPU \([0-9.]*\) s$/\1 \2/p' "$tmp/sup.err")
            echo "  supervisor CPU / solver CPU: $cpu"
            sup_cpu="$sup_cpu ${cpu%% *}"
            kid_cpu="$kid_cpu ${cpu##* }"
        fi
        t1=$(now)
        dt=$(awk "BEGIN { printf \"%.3f\", $t1 - $t0 }")
        echo "run $i $mode: $dt s"
        if [ $mode = shell ]; then
            shell_times="$shell_times $dt"
            last_shell=$dt
        else
            sup_times="$sup_times $dt"
            last_sup=$dt
        fi
        rm -rf "$c"
    done
    pair_ratios="$pair_ratios $(awk "BEGIN { printf \"%.4f\", $last_sup / $last_shell }")"
    i=$((i + 1))
done
median() { echo "$@" | tr ' ' '\n' | grep . | sort -n | awk '{ a[NR] = $1 } END { if (NR % 2) print a[(NR + 1) / 2]; else print (a[NR / 2] + a[NR / 2 + 1]) / 2 }'; }
ms=$(median $shell_times)
mp=$(median $sup_times)
lines=$(awk "BEGIN { print $steps * 10 }")
echo "steps per run: $steps (about $lines log lines)"
echo "median shell:      $ms s"
echo "median supervised: $mp s"
mc=$(median $sup_cpu)
mk=$(median $kid_cpu)
echo "median supervisor CPU: $mc s, median solver CPU: $mk s"
awk "BEGIN { printf \"supervisor CPU / solver CPU: %.2f %%\\n\", 100 * $mc / $mk }"
echo "median of the per-pair ratios supervised/shell: $(median $pair_ratios)"
awk "BEGIN { printf \"ratio of the medians supervised/shell: %.4f (%+.2f %%)\n\", $mp / $ms, 100 * ($mp / $ms - 1) }"
