#!/usr/bin/env bash
# Slurm batch example: the paper scene at paper resolution on many ranks.
#   sbatch scripts/slurm_seawall.sh [SCENE] [RUN_DIR]
# Set-up once on the login node from the repository root: `make setup`.
# USE_SRUN=1 starts LAMMPS with srun (clusters whose MPI must be launched by Slurm) instead
# of the wheel's mpirun.
#SBATCH --job-name=seawall
#SBATCH --ntasks=64
#SBATCH --time=04:00:00
#SBATCH --output=seawall-%j.out
set -euo pipefail
cd "${SLURM_SUBMIT_DIR:-$(dirname "$0")/..}"
scene=${1:-inputs/scenes/seawall_paper.toml}
run_dir=${2:-runs/$(basename "$scene" .toml)-${SLURM_JOB_ID:-local}}
ntasks=${SLURM_NTASKS:-2}
source .venv/bin/activate                 # lmp, mpirun and LAMMPS_PLUGIN_PATH
export OMP_NUM_THREADS=1
if [ "${USE_SRUN:-0}" = 1 ]; then
  seawall prepare "$scene" --np "$ntasks" --out "$run_dir"     # run.json: scene + versions
  # shellcheck disable=SC2046  # the -var pairs must split into words
  (cd "$run_dir" && srun lmp -in "$OLDPWD/inputs/wave.in" -log log.lammps \
      $(cd "$OLDPWD" && seawall vars "$scene" --np "$ntasks"))
else
  seawall run "$scene" --np "$ntasks" --out "$run_dir"
fi
seawall reduce "$run_dir"
seawall plot "$run_dir"
