# Conda environment for `snakemake --sdm conda` (e.g. on a cluster). The default run uses
# the project's .venv/ built by `make`, from the same pinned requirements.
name: granular-containers
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - pip:
      - -r requirements.txt
