# The two commands of the README, and the environment they share.
#   make reproduce   set up .venv/ and run the full reproduction pipeline
#   make test        set up .venv/ and run the test suite: tests/unit/, then tests/integration/
#   make test-fast   the unit tier only (tests/unit/: no LAMMPS, no Snakemake; under a minute)
#   make test-slurm  the SLURM tier: start a one-node SLURM here (root), run it, stop it
#   make test-browser  the HTML report read in Chromium at a laptop's size (root: installs it)
#   make test-lammps-system  the paper's scenes in Debian's LAMMPS against the wheel's (root: installs it)
PYTHON ?= python3.11
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
CORES  ?= 2

.PHONY: reproduce test test-fast test-slurm test-browser test-lammps-system benchmark lint clean

UV     := $(BIN)/uv pip install --quiet --python $(BIN)/python

# uv (envs/bootstrap.txt) installs the pinned requirements, byte-compiled as pip does
$(STAMP): envs/requirements.txt envs/bootstrap.txt
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check -r envs/bootstrap.txt
	$(UV) --compile-bytecode -r envs/requirements.txt
	# the command granular-containers, from this checkout (editable: a path in site-packages)
	$(UV) --no-deps --no-build-isolation -e .
	touch $(STAMP)

reproduce: $(STAMP)
	PATH="$(abspath $(BIN)):$$PATH" snakemake --cores $(CORES)
	$(MAKE) --no-print-directory results/report.html

# snakemake's HTML report with the figures, remade only when the pipeline changed the report
results/report.html: results/report.md
	PATH="$(abspath $(BIN)):$$PATH" snakemake --report $@

test: $(STAMP)
	$(BIN)/python -m pytest

test-fast: $(STAMP)
	$(BIN)/python -m pytest tests/unit

# pytest -m slurm through profiles/slurm + profiles/slurm-local on scripts/slurm-local.sh's
# cluster (installs slurm-wlm and munge if missing); the cluster is stopped whatever the result
test-slurm: $(STAMP)
	scripts/slurm-local.sh start
	$(BIN)/python -m pytest -m slurm; status=$$?; scripts/slurm-local.sh stop && exit $$status

# pytest -m browser: the HTML report of a small pipeline run read in Debian's chromium at
# 1366x768 (Playwright, pinned in envs/); installs chromium with apt-get if missing (root)
test-browser: $(STAMP)
	command -v chromium > /dev/null || (apt-get update -qq && \
		DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium > /dev/null)
	$(BIN)/python -m pytest -m browser

# pytest -m lammps_system: every paper scene through simulate --engine lammps in Debian's
# LAMMPS (GRANULAR_CONTAINERS_LMP=$(DEBIAN_LMP)) and in the wheel's, wall peaks within 1e-9;
# installs Debian's lammps with apt-get if missing (root)
DEBIAN_LMP ?= /usr/bin/lmp
test-lammps-system: $(STAMP)
	test -x $(DEBIAN_LMP) || (apt-get update -qq && \
		DEBIAN_FRONTEND=noninteractive apt-get install -y -qq lammps > /dev/null)
	DEBIAN_LMP=$(DEBIAN_LMP) $(BIN)/python -m pytest -m lammps_system

benchmark: $(STAMP)
	$(BIN)/python benchmarks/reference_step.py

lint: $(STAMP)
	$(BIN)/ruff check analysis tests benchmarks

clean:
	rm -rf results .snakemake
