#!/bin/bash
# A Slurm job array computing one freeswing result in N parts (docs/scaling.md): a
# failure-tolerance report (one joint group per task) or one post-failure workspace (a share
# of every round's samples per task). Submit with
#   sbatch --array=1-4 examples/slurm/shard.sbatch report ARM OUTDIR [report options...]
#   sbatch --array=1-4 examples/slurm/shard.sbatch workspace ARM OUTDIR --failed-joint K [options...]
# then merge with
#   freeswing merge OUTDIR/part-*-of-4.json --out OUTDIR          (report: a folder)
#   freeswing merge OUTDIR/part-*-of-4.json --json OUTDIR/w.json  (workspace; also --npy, --out F.png)
# Outside Slurm (a dry run, as tried for docs/scaling.md):
#   for i in 1 2 3 4; do SLURM_ARRAY_TASK_ID=$i SLURM_ARRAY_TASK_COUNT=4 bash examples/slurm/shard.sbatch report ARM OUTDIR; done
#SBATCH --job-name=freeswing-shard
#SBATCH --cpus-per-task=2
#SBATCH --time=01:00:00
set -euo pipefail
usage="usage: shard.sbatch report|workspace ARM OUTDIR [options...]"
command=${1:?$usage}
arm=${2:?$usage}
outdir=${3:?$usage}
shift 3
case "$command" in
    report | workspace) ;;
    *) echo "$usage" >&2; exit 2 ;;
esac
i=${SLURM_ARRAY_TASK_ID:?run as a job array (sbatch --array=1-N)}
n=${SLURM_ARRAY_TASK_COUNT:?run as a job array (sbatch --array=1-N)}
freeswing=${FREESWING:-freeswing}
mkdir -p "$outdir"
"$freeswing" "$command" "$arm" --shard "$i/$n" --json "$outdir/part-$i-of-$n.json" --quiet "$@"
