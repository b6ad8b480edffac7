# The one-node SLURM of scripts/slurm-local.sh, used on top of the cluster profile:
#   snakemake --profile profiles/slurm --profile profiles/slurm-local ...
# Snakemake reads the profiles in order and a later one replaces an earlier one's keys whole
# (not merged), so only what differs is here; default-resources must be restated in full
# (tests/integration/test_slurm.py checks it equals profiles/slurm's but for account and
# partition).
# No account: the local cluster has none (no accounting). The plugin then warns "No SLURM
# account given, trying to guess", fails to guess (sacct) and submits without -A. (Its
# slurm-no-account flag is not read by the pinned plugin, 2.8.0.)
default-resources:
  slurm_partition: local        # the partition scripts/slurm-local.sh writes
  runtime: 10
  mem_mb: 2000
  cpus_per_task: 1
# One machine, one user: poll every 2 s (a status query here takes ~10 ms); squeue stays the
# status query, as the cluster's MinJobAge (300 s) is over three such intervals and over the
# plugin's longest gap between polls (180 s).
slurm-init-seconds-before-status-checks: 2
