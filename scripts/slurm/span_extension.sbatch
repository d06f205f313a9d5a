#!/bin/bash
# The span-extension pipeline as a Slurm batch job. Submit from the repository root:
#
#     sbatch scripts/slurm/span_extension.sbatch
#
# Resubmitting the same script resumes the run: finished stages are skipped and an
# interrupted solver restarts from its last written time.
#
# --ntasks must equal the pipeline's cfd.parallel.np (add `parallel: {np: 4}` to the cfd
# section of the YAML; without it the solvers run serially and one task is enough).
#
# --signal=B:USR1@300 sends SIGUSR1 to the batch shell 5 minutes before the time limit; the
# shell *is* `pipeline` (exec below), which asks each solver to write its current time and
# stop, records the stage as cancelled and exits. Keep the margin above the time one solver
# step plus one write takes on your mesh.
#
#SBATCH --job-name=span-extension
#SBATCH --ntasks=4
#SBATCH --time=02:00:00
#SBATCH --signal=B:USR1@300
#SBATCH --output=span-extension.%j.out

set -euo pipefail

# OpenFOAM: Debian's package is found on PATH (pipeline sets WM_PROJECT_DIR itself); a site
# installation is loaded the site's way, e.g. `module load openfoam` or sourcing its bashrc.

exec pipeline run pipelines/span_extension.yaml --work-dir runs/span_extension
