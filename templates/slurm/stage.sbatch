#!/bin/bash
# {{ label }}
# Written by `pipeline run --executor slurm`, which submits it as
#   sbatch --parsable [--dependency=afterok:<ids>] {{ script }}
# Submitting it again resumes the work: done stages are skipped, an interrupted solver
# continues from its last written time.
#SBATCH --job-name={{ name }}
#SBATCH --output={{ output }}
#SBATCH --ntasks={{ ntasks }}
#SBATCH --time={{ time }}
#SBATCH --signal=B:USR1@{{ signal_seconds }}
#SBATCH --kill-on-invalid-dep=yes
{%- if partition %}
#SBATCH --partition={{ partition }}
{%- endif %}
{%- if account %}
#SBATCH --account={{ account }}
{%- endif %}
{%- for arg in sbatch_args %}
#SBATCH {{ arg }}
{%- endfor %}

set -eu
cd {{ cwd }}
# The ranks chosen without cfd.parallel count these cores, in every job alike.
export PIPELINE_CORES={{ cores }}
export PIPELINE_MPI_LAUNCHER={{ launcher }}
# exec: the batch shell becomes `pipeline`, which turns the time-limit warning (SIGUSR1)
# into a clean stop of its solvers (a shell would die of it).
exec {{ command }}
