# Snakemake profile for a SLURM cluster (snakemake-executor-plugin-slurm, pinned in envs/).
#   snakemake --profile profiles/slurm                       # uses the project's .venv on the nodes
#   snakemake --profile profiles/slurm --sdm conda           # or builds envs/pipeline.yaml per rule
# Set your account and partition below (or with --default-resources on the command line).
executor: slurm
jobs: 100
latency-wait: 60
retries: 1
printshellcmds: true
default-resources:
  slurm_account: "CHANGE_ME"
  slurm_partition: "CHANGE_ME"
  runtime: 10          # minutes
  mem_mb: 2000
  cpus_per_task: 1
set-resources:
  lammps_run:          # lmp (~2-4 us per step), then MDAnalysis reads up to ~10^4 dump frames
    runtime: 30
    mem_mb: 4000
  accuracy_scene:      # every method over the timestep sweep: a few minutes per scene
    runtime: 30
    mem_mb: 4000
  report:
    runtime: 20
    mem_mb: 8000
  summary_figures:
    mem_mb: 4000
