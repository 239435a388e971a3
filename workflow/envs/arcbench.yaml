# The software environment of every rule: the pinned packages of environment.lock plus this
# package. `make venv` builds the same set as .venv (the default, no conda needed); this file
# lets `snakemake --sdm conda` build it instead.
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - pip:
      - -r ../../environment.lock
      - -e ../..
