#!/bin/bash
# The whole span-extension pipeline as ONE hand-written Slurm batch job. Submit from the
# repository root:
#
#     sbatch scripts/slurm/span_extension.sbatch
#
# `pipeline run pipelines/span_extension.yaml --executor slurm` does better: a job per solver
# stage, each sized and timed for its stage, with dependencies (README, "On a cluster").
#
# Resubmitting this script resumes the run: finished stages are skipped and an interrupted
# solver restarts from its last written time.
#
# --ntasks: the ranks. Without `cfd.parallel` in the spec, the program chooses the ranks for
# the SLURM_NTASKS cores of this job (2 for the paper case's mesh, serial for small meshes);
# with `cfd.parallel: {np: N}`, --ntasks must be N (a solver stage refuses to start otherwise).
#
# --signal=B:USR1@300 sends SIGUSR1 to the batch shell 5 minutes before the time limit; the
# shell *is* `pipeline` (exec below), which asks each solver to write its current time and
# stop, records the stage as cancelled and exits. Keep the margin above the time one solver
# step plus one write takes on your mesh.
#
#SBATCH --job-name=span-extension
#SBATCH --ntasks=2
#SBATCH --time=02:00:00
#SBATCH --signal=B:USR1@300
#SBATCH --kill-on-invalid-dep=yes
#SBATCH --output=span-extension.%j.out

set -euo pipefail

# OpenFOAM: Debian's package is found on PATH (pipeline sets WM_PROJECT_DIR itself); a site
# installation is loaded the site's way, e.g. `module load openfoam` or sourcing its bashrc.

exec pipeline run pipelines/span_extension.yaml --work-dir runs/span_extension --executor local
