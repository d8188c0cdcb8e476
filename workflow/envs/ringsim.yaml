# Software environment of every rule (used with `snakemake --sdm conda`); without it the
# rules run in the current environment, where `pip install -e .` provides the same.
channels:
  - conda-forge
dependencies:
  - python>=3.10
  - numpy
  - numba
  - scipy
  - xarray
  - netcdf4
  - matplotlib
  - pyyaml
  - jsonschema
  - pyfftw
  - pip
  - pip:
      - -e ../..
