#!/bin/bash
#SBATCH --job-name=gearscope-sweep
#SBATCH --array=0-15
#SBATCH --cpus-per-task=4
# A breakage × speed sweep spread over a Slurm cluster: one `gearscope sweep --shard K/N`
# per array task (N = the array's size), each writing OUT_DIR/part-K.csv. Merge the parts
# afterwards with scripts/slurm-merge.sbatch, submitted to start when every task has
# succeeded:
#
#   id=$(sbatch --parsable scripts/slurm-sweep.sbatch)
#   sbatch --dependency=afterok:$id scripts/slurm-merge.sbatch     # -> OUT_DIR/sweep.csv
#
# The environment overrides the binary, the grid, the run length and the output folder
# (sbatch passes the submitting shell's environment on):
#   GEARSCOPE  the binary (default: `gearscope` on PATH)
#   BREAKAGES  breakage list (default 0,0.05,0.1,0.2,...,1: 12 sizes)
#   SPEEDS     speed list, rpm (default 60,80,...,320: 14 speeds)
#   DURATION   simulated time of each run, s (default 5)
#   OUT_DIR    where the parts go (default the submit directory)
set -euo pipefail
GEARSCOPE="${GEARSCOPE:-gearscope}"
BREAKAGES="${BREAKAGES:-0,0.05,0.1,0.2,0.3,0.4,0.5,0.6,0.7,0.8,0.9,1}"
SPEEDS="${SPEEDS:-60,80,100,120,140,160,180,200,220,240,260,280,300,320}"
DURATION="${DURATION:-5}"
OUT_DIR="${OUT_DIR:-$SLURM_SUBMIT_DIR}"
"$GEARSCOPE" sweep --breakage "$BREAKAGES" --speed "$SPEEDS" --duration "$DURATION" \
  --jobs "${SLURM_CPUS_PER_TASK:-1}" \
  --shard "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT" \
  --out "$OUT_DIR/part-$SLURM_ARRAY_TASK_ID.csv"
