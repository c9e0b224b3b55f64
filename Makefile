# spherio: make run | make test | make test-fast | make bench | make scale | make validate | make validate-flow | make calibrate | make eos | make docs
PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: run test test-fast lint bench scale validate validate-flow calibrate eos docs clean

# byte-compile the package and the tests before they run: where the interpreter may not write its bytecode
# (PYTHONDONTWRITEBYTECODE, a read-only tree) every process would compile spherio's ~90 modules from source again,
# 0.2-0.4 s a process; make test starts a few hundred (spherio warmup does the same for an installed spherio)
BYTECODE := $(BIN)/python -m compileall -q -j 0

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $(STAMP)

## run: the default job, Au+Au at 200 GeV (optns/auau.optns) into ./auau/ (spherio warmup first: the kernels are
## compiled once per installation, about a minute on 2 cores, seconds when they are cached)
run: $(STAMP)
	$(BIN)/spherio warmup
	$(BIN)/spherio run optns/auau.optns -o auau

## test: lint and the whole test suite
test: $(STAMP)
	$(BIN)/ruff check spherio_cli tests benchmarks calibration
	$(BIN)/mypy
	$(BYTECODE) spherio_cli tests benchmarks
	NUMBA_NUM_THREADS=1 $(BIN)/python -m pytest -q -n 2 -m "not threads" --durations=15
	$(BIN)/python -m pytest -q -m threads

## test-fast: the inner loop, the tests not marked slow (89 s on 2 cores)
test-fast: $(STAMP)
	$(BIN)/ruff check spherio_cli tests benchmarks calibration
	$(BYTECODE) spherio_cli tests benchmarks
	NUMBA_NUM_THREADS=1 $(BIN)/python -m pytest -q -n 2 -m "not slow and not threads" --durations=5

lint: $(STAMP)
	$(BIN)/ruff check spherio_cli tests benchmarks calibration

## bench: timings printed as a table and written to benchmarks/results.json
bench: $(STAMP)
	$(BIN)/python benchmarks/run.py --json benchmarks/results.json

## scale: 100 events of the default job on 2 workers: events per hour and memory per worker (docs/cluster.md; > 1 h)
scale: $(STAMP)
	$(BIN)/python benchmarks/scale.py --events 100 --workers 2 --json benchmarks/scale.json

## validate: SPH against Bjorken, Gubser, the shock tube (PHYSICS.md 4) and viscous Bjorken and Gubser flow: plots and README in docs/validation/
validate: $(STAMP)
	$(BIN)/python validation/run.py --out docs/validation

## validate-flow: eps_p(tau) of smooth elliptic states, converged and against MUSIC (docs/validation/flow.md; ~15 min)
validate-flow: $(STAMP)
	$(BIN)/python validation/flow.py --out docs/validation

## calibrate: the default jobs' dN_ch/deta against the data they are calibrated to; exit 1 when 5% off (docs/calibration.md; ~30 min)
calibrate: $(STAMP)
	$(BIN)/python calibration/calibrate.py --out build/calibration

## eos: regenerate eos_tables/ (SPheRIO's 13 EOS data files of ieos 02; ~20 s)
eos: $(STAMP)
	$(BIN)/spherio eos build --ieos 02 -o eos_tables

## docs: regenerate docs/options.md (keyword table), docs/eos-tables.md (EOS file formats), docs/fzout.md
docs: $(STAMP)
	$(BIN)/python -m spherio_cli.options.reference > docs/options.md
	$(BIN)/python -c "import sys; from spherio_cli.eos.files import reference; sys.stdout.write(reference())" > docs/eos-tables.md
	$(BIN)/python -c "import sys; from spherio_cli.output.fzout import reference; sys.stdout.write(reference())" > docs/fzout.md

clean:
	rm -rf $(VENV) auau .pytest_cache .ruff_cache
