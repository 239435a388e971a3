# Set-up and entry points. Every target that runs code first makes sure .venv matches
# environment.lock: the venv is rebuilt when it is missing or older than the lock.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
TARGET ?= results/tables/official_audits.csv
# -qq: errors only (a failed install still shows pip's message)
PIP_QUIET := --quiet --quiet --disable-pip-version-check --no-input

.PHONY: help run smoke test bench lock lint venv sysdeps sysdeps-test report

# `make help` lists every target with the line after its `## ` marker.
help: ## this list
	@grep -E '^[a-z-]+:.*## ' $(MAKEFILE_LIST) | sed -E 's/^([a-z-]+):.*## (.*)$$/  make \1\t\2/' | expand -t 16

venv: $(STAMP) ## create .venv from environment.lock (when missing or older than the lock)

# System packages the workflow and tests need, as command:package: strace (the leakage audit
# traces scorer jobs), Chromium and its driver (the report test clicks through the HTML report),
# SLURM and munge (the SLURM test runs a one-node cluster on 127.0.0.1, .ci/slurm-cluster.sh).
# Installed with apt-get when missing and this user can (root, or password-less sudo);
# otherwise set-up stops here naming the exact command.
RUN_DEPS := strace:strace
TEST_DEPS := $(RUN_DEPS) chromium:chromium chromedriver:chromium-driver \
	slurmctld:slurmctld slurmd:slurmd sbatch:slurm-client munged:munge
define install_missing
missing=""; for p in $(1); do command -v $${p%%:*} >/dev/null 2>&1 || missing="$$missing $${p#*:}"; done; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" -eq 0 ]; then SUDO=""; elif sudo -n true 2>/dev/null; then SUDO="sudo -n"; \
	  else echo "set-up: missing system packages:$$missing; install them with: sudo apt-get install -y$$missing" >&2; exit 1; fi; \
	  command -v apt-get >/dev/null 2>&1 || { echo "set-up: missing system packages:$$missing and no apt-get here; install them with your package manager" >&2; exit 1; }; \
	  echo "set-up: installing$$missing with apt-get"; \
	  $$SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq$$missing \
	    || { echo "set-up: apt-get could not install$$missing; run: sudo apt-get install -y$$missing" >&2; exit 1; }; \
	fi
endef
sysdeps:
	@$(call install_missing,$(RUN_DEPS))
sysdeps-test:
	@$(call install_missing,$(TEST_DEPS))

# --no-deps: the lock is the complete, resolved set, so pip must not resolve again
# (and can never pull a CUDA build of torch behind our back). A failed install stops here with
# pip's own error, and no stamp is written (tests/test_setup.py runs it on a broken lock).
$(STAMP): environment.lock pyproject.toml
	rm -rf $(VENV)
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install $(PIP_QUIET) --no-deps -r environment.lock
	$(BIN)/pip install $(PIP_QUIET) --no-deps --no-build-isolation -e .
	$(BIN)/python -c "import arcbench, torch, snakemake; assert torch.__version__.startswith('2.13.0'), torch.__version__"
	touch $(STAMP)

run: sysdeps $(STAMP) ## the main job: Table 2 (results/tables/official_audits.csv), default config
	$(BIN)/snakemake --cores all $(TARGET)

# The whole DAG at smoke scale in a scratch working directory of its own (its own store too),
# so it never mixes with the checkout's results.
SMOKE_DIR ?= .smoke
smoke: sysdeps $(STAMP) ## every table and figure at smoke scale, in .smoke/ (SMOKE_DIR=...)
	mkdir -p $(SMOKE_DIR)
	printf 'scale: smoke\nstore: %s/.arcbench/store\n' "$(abspath $(SMOKE_DIR))" > $(SMOKE_DIR)/overlay.yaml
	$(BIN)/snakemake --cores all -s $(CURDIR)/Snakefile --directory $(abspath $(SMOKE_DIR)) --configfile $(abspath $(SMOKE_DIR))/overlay.yaml -- all
	@echo "smoke results: $(abspath $(SMOKE_DIR))/results"

# The HTML report of the configured run: every table and figure with caption and lineage,
# grouped by the paper's sections (builds what is missing first).
REPORT ?= results/report.html
report: sysdeps $(STAMP) ## the HTML report (results/report.html) of every table and figure
	$(BIN)/snakemake --cores all report_pages
	$(BIN)/snakemake --report $(REPORT) report_pages

# Two xdist workers: the users of the smoke build run in order on one (tests/conftest.py),
# the other tests beside them on the other.
test: sysdeps-test $(STAMP) ## set-up, then the whole test suite
	$(BIN)/pytest -n 2 --dist loadgroup

# The planner's peer benchmark runs in a venv of its own: our lock plus the peer package,
# both with --no-deps (the peer's declared dependencies would pull a CUDA torch).
BENCH_VENV := .bench-venv
BENCH_STAMP := $(BENCH_VENV)/.installed
$(BENCH_STAMP): environment.lock bench/peer-requirements.txt pyproject.toml
	rm -rf $(BENCH_VENV)
	$(PYTHON) -m venv $(BENCH_VENV)
	$(BENCH_VENV)/bin/pip install $(PIP_QUIET) --no-deps -r environment.lock
	$(BENCH_VENV)/bin/pip install $(PIP_QUIET) --no-deps -r bench/peer-requirements.txt
	$(BENCH_VENV)/bin/pip install $(PIP_QUIET) --no-deps --no-build-isolation -e .
	$(BENCH_VENV)/bin/python -c "import importlib.util as u, torch; assert u.find_spec('stable_worldmodel'), 'no stable-worldmodel'; assert torch.__version__.startswith('2.13.0'), torch.__version__"
	touch $(BENCH_STAMP)

bench: $(STAMP) $(BENCH_STAMP) ## speed benchmarks, as ratios against raw limits measured in the same run
	$(BIN)/python -m bench
	$(BENCH_VENV)/bin/python -m bench.peer_cem

lint: $(STAMP) ## ruff, snakefmt and snakemake --lint
	$(BIN)/ruff check src tests bench workflow/scripts examples
	$(BIN)/snakefmt --check Snakefile workflow/rules
	$(BIN)/snakemake --lint

# Resolve requirements.in in a throw-away venv (torch first, so the CPU wheel is taken),
# then freeze every installed package. The +cpu local label is dropped so the pin reads
# torch==2.13.0, which the CPU wheel satisfies. The current lock's pins are kept as
# constraints (as pip-compile keeps existing pins): a package added to requirements.in is
# resolved against them and nothing else moves. To upgrade, delete environment.lock first.
LOCK_KEEP := $(if $(wildcard environment.lock),-c environment.lock)
lock: ## regenerate environment.lock from requirements.in (current pins kept)
	rm -rf .lock-venv
	$(PYTHON) -m venv .lock-venv
	.lock-venv/bin/pip install $(PIP_QUIET) torch==2.13.0 $(LOCK_KEEP)
	.lock-venv/bin/pip install $(PIP_QUIET) -r requirements.in $(LOCK_KEEP)
	( echo "# Generated by 'make lock' from requirements.in on Python $$($(PYTHON) -c 'import platform; print(platform.python_version())'). Do not edit."; \
	  .lock-venv/bin/pip freeze --all --exclude pip | sed -E 's/^torch==([0-9.]+)\+cpu$$/torch==\1/' ) > environment.lock.tmp
	mv environment.lock.tmp environment.lock
	rm -rf .lock-venv
