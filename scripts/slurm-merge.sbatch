#!/bin/bash
#SBATCH --job-name=gearscope-merge
#SBATCH --cpus-per-task=1
# Merges the parts of scripts/slurm-sweep.sbatch into OUT_DIR/sweep.csv (`gearscope sweep
# merge` refuses parts of different sweeps, versions or grids, and duplicate points).
# Submit it with --dependency=afterok:<the array's job id>. Environment: GEARSCOPE,
# OUT_DIR as for the sweep.
set -euo pipefail
GEARSCOPE="${GEARSCOPE:-gearscope}"
OUT_DIR="${OUT_DIR:-$SLURM_SUBMIT_DIR}"
"$GEARSCOPE" sweep merge "$OUT_DIR"/part-*.csv --out "$OUT_DIR/sweep.csv"
