#!/bin/bash
# A Slurm job array computing the failure-tolerance report of one arm in N parts, one joint
# group per task (docs/scaling.md). Submit with
#   sbatch --array=1-4 examples/slurm/report.sbatch ARM OUTDIR [report options...]
# then merge with
#   freeswing merge OUTDIR/part-*-of-4.json --out OUTDIR
# Outside Slurm (a dry run, as tried for docs/scaling.md):
#   for i in 1 2 3 4; do SLURM_ARRAY_TASK_ID=$i SLURM_ARRAY_TASK_COUNT=4 bash examples/slurm/report.sbatch ARM OUTDIR; done
#SBATCH --job-name=freeswing-report
#SBATCH --cpus-per-task=2
#SBATCH --time=01:00:00
set -euo pipefail
arm=${1:?usage: report.sbatch ARM OUTDIR [report options...]}
outdir=${2:?usage: report.sbatch ARM OUTDIR [report options...]}
shift 2
i=${SLURM_ARRAY_TASK_ID:?run as a job array (sbatch --array=1-N)}
n=${SLURM_ARRAY_TASK_COUNT:?run as a job array (sbatch --array=1-N)}
freeswing=${FREESWING:-freeswing}
mkdir -p "$outdir"
"$freeswing" report "$arm" --shard "$i/$n" --json "$outdir/part-$i-of-$n.json" --quiet "$@"
