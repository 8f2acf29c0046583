#!/usr/bin/env bash
# Basin stability on a Slurm cluster: one MPI process per allocated core (Open MPI's mpirun reads
# the allocation), a checkpoint on the shared file system, and the same script submitted again
# after a kill (the time limit, a lost node, scancel) resumes where the job stopped. The result
# files are the same bytes as an uninterrupted run's, for any number of processes (docs/basin.md,
# "On a cluster").
#
#   sbatch examples/cluster/basin_slurm.sh                  # the study below
#   sbatch examples/cluster/basin_slurm.sh --set sigma2=86.85 --box y:-0.001:0.001 --samples 100000
#   sbatch --dependency=afterany:JOBID examples/cluster/basin_slurm.sh ...   # resume after JOBID
#
# Arguments: basin's options (without --checkpoint, --resume, --out); none: the study below.
# Environment: OUT (result folder, default basin_out), CHECKPOINT (default basin_checkpoint), both
# under the submission folder; STICKSLIP (the program, default the one on PATH); MPIEXEC (default
# mpirun) and NP (processes, default Slurm's task count: every allocated core).
#SBATCH --job-name=stickslip-basin
#SBATCH --nodes=2
#SBATCH --ntasks-per-node=32
#SBATCH --cpus-per-task=1
#SBATCH --time=04:00:00
#SBATCH --output=stickslip-basin-%j.log
set -euo pipefail
here="${SLURM_SUBMIT_DIR:-$PWD}"
out="${OUT:-$here/basin_out}"
checkpoint="${CHECKPOINT:-$here/basin_checkpoint}"
stickslip="${STICKSLIP:-stickslip}"
mpiexec="${MPIEXEC:-mpirun}"
np="${NP:-${SLURM_NTASKS:-2}}"

study=("$@")
if [ ${#study[@]} -eq 0 ]; then
  # The bistable band of the paper's belt (between the Hopf point and the fold of cycles), along
  # sigma2: which of the equilibrium and the stick-slip cycle a start in the box reaches.
  study=(--box x:0.0105:0.0113 --box y:-0.0005:0.0005 --samples 20000 --seed 1
         --param sigma2 --from 86.76 --to 86.9 --n 15 --t-end 300)
fi

# The checkpoint folder of an earlier run of the same study has its run.key: go on from its chunks.
# (Another study's folder is refused, exit status 2, before anything is computed.)
resume=()
[ -f "$checkpoint/run.key" ] && resume=(--resume)

# One thread per process (basin's default under mpirun); rank 0 prints the whole job's progress
# and the time left on stderr (the job's log). The result folder appears only when every chunk
# is done, in one rename.
exec "$mpiexec" -n "$np" "$stickslip" basin "${study[@]}" \
  --checkpoint "$checkpoint" "${resume[@]}" --out "$out"
