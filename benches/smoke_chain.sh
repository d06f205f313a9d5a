#!/bin/sh
# Overhead of `pipeline run` on the whole smoke chain against the same OpenFOAM commands run
# from a plain shell script, alternating, several times (issue 4: target within 1 % of the
# script's wall time).
#
# Usage: benches/smoke_chain.sh [RUNS]      (default 3; needs Debian's OpenFOAM and
#                                            `cargo build --release`)
#
# The shell side starts from the case files `pipeline` wrote in an untimed template run
# (dictionaries, STL, initial fields, the pointMotionU list) and runs exactly the commands of
# the stages: blockMesh, surfaceFeatureExtract, snappyHexMesh -overwrite, checkMesh,
# simpleFoam; copy the mesh; pimpleFoam to the end of the morph; remove meshPhi, switch to
# staticFvMesh, pimpleFoam to the end of the settle. `pipeline run` additionally writes the
# files itself, supervises every solver, parses the force history, solves the p-k problem at
# every evaluation time and draws the report: all of that counts against it.
set -eu
runs=${1:-3}
top=$(cd "$(dirname "$0")/.." && pwd)
bin="$top/target/release/pipeline"
spec="$top/pipelines/span_extension_smoke.yaml"
export WM_PROJECT_DIR=${WM_PROJECT_DIR:-/usr/share/openfoam}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

"$bin" run "$spec" --work-dir "$tmp/template" >/dev/null
tpl="$tmp/template/case"

shell_chain() {
    c=$1
    mkdir -p "$c/steady/constant" "$c/unsteady/constant"
    cp -r "$tpl/steady/system" "$tpl/steady/0" "$c/steady/"
    cp -r "$tpl/steady/constant/triSurface" "$tpl/steady/constant/"*Properties "$c/steady/constant/"
    rm -f "$c/steady/constant/triSurface/"*.eMesh
    cp -r "$tpl/unsteady/system" "$tpl/unsteady/0" "$c/unsteady/"
    cp "$tpl/unsteady/constant/"*Properties "$c/unsteady/constant/"
    (
        cd "$c/steady"
        blockMesh > log.blockMesh 2>&1
        surfaceFeatureExtract > log.surfaceFeatureExtract 2>&1
        snappyHexMesh -overwrite > log.snappyHexMesh 2>&1
        checkMesh > log.checkMesh 2>&1
        simpleFoam > log.simpleFoam 2>&1
        cd ../unsteady
        cp -r ../steady/constant/polyMesh constant/
        cat > constant/dynamicMeshDict <<'EOT'
FoamFile { version 2.0; format ascii; class dictionary; location "constant"; object dynamicMeshDict; }
dynamicFvMesh       dynamicMotionSolverFvMesh;
motionSolverLibs    ("libfvMotionSolvers.so");
motionSolver        velocityLaplacian;
diffusivity         quadratic inverseDistance (wing tip);
EOT
        foamDictionary system/controlDict -entry endTime -set 0.02 > /dev/null
        pimpleFoam > log.pimpleFoam.morph 2>&1
        rm -f 0.02/meshPhi
        foamDictionary constant/dynamicMeshDict -entry dynamicFvMesh -set staticFvMesh > /dev/null
        foamDictionary system/controlDict -entry endTime -set 0.04 > /dev/null
        pimpleFoam > log.pimpleFoam.settle 2>&1
    )
}

now() { date +%s.%N; }
: > "$tmp/times"
i=1
while [ "$i" -le "$runs" ]; do
    for mode in pipeline shell; do
        t0=$(now)
        if [ $mode = pipeline ]; then
            "$bin" run "$spec" --work-dir "$tmp/p$i" > /dev/null 2>&1
        else
            shell_chain "$tmp/s$i"
        fi
        t1=$(now)
        w=$(awk "BEGIN { print $t1 - $t0 }")
        echo "run $i $mode: $w s"
        echo "$mode $w" >> "$tmp/times"
    done
    rm -rf "$tmp/p$i" "$tmp/s$i"
    i=$((i + 1))
done
awk '
    $1 == "pipeline" { p[np++] = $2 } $1 == "shell" { s[ns++] = $2 }
    function med(a, n,   i, j, t) { for (i = 0; i < n; i++) for (j = i + 1; j < n; j++) if (a[j] < a[i]) { t = a[i]; a[i] = a[j]; a[j] = t }
        return n % 2 ? a[int(n / 2)] : (a[n / 2 - 1] + a[n / 2]) / 2 }
    END { mp = med(p, np); ms = med(s, ns)
          printf "median pipeline run: %.3f s, median shell script: %.3f s, ratio %.4f (%+.2f %%)\n", mp, ms, mp / ms, 100 * (mp / ms - 1) }
' "$tmp/times"
