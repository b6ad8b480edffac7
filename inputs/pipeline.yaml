# Configuration of the reproduction pipeline (Snakefile), validated against
# inputs/schemas/pipeline.schema.json.
# scenes: "all" runs every inputs/scenes/*.yaml; or list scene names (file stems) to run.
scenes: all
# The accuracy study run by `snakemake accuracy` (and the default run): its configuration.
accuracy_study: inputs/studies/accuracy.yaml
# The disagreement studies (`snakemake disagreements`): each claims-table row that disagrees
# with the paper examined by runs (their section of the report); omit the key to skip them.
disagreements_study: inputs/studies/disagreements.yaml
# The design search (`snakemake design`, not in the default run): its configuration.
design_study: inputs/studies/design.yaml
# Chain lengths (beads) of the cost-against-length benchmark (benchmarks/scale.py) in the report.
cost_sizes: [32, 100, 1000, 10000, 100000]
# LAMMPS' raw dumps are deleted once read into trajectory.h5md (which holds every number they
# do); true keeps them in results/<scene>/lammps/run/ (about 245 MB for the paper's scenes).
keep_dumps: false
# The LAMMPS to run (default: the lammps wheel's lmp in .venv/): a command line, which may
# start with its MPI launcher; --lmp and GRANULAR_CONTAINERS_LMP take precedence (docs/formats.md).
# lammps: {command: "mpirun -np 4 /opt/lammps/bin/lmp"}
# Each job's step runs in a child forked from one warm Python process that has imported the
# scientific stack once (analysis.warm: local execution only), not in a fresh Python
# that imports it again (2-3 s of CPU a job); false runs every step in a fresh process.
warm_interpreter: true
