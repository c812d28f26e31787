# Two commands for a newcomer: `make demo` and `make test`. Both build .venv themselves.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: demo test venv clean references verify bench clean-machine-test cluster-test test-interpreters

$(STAMP): pyproject.toml requirements.txt
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[test,bench]'
	touch $(STAMP)

venv: $(STAMP)

# Each run is labelled and its exit status printed beside the one expected; make fails if one differs.
demo: $(STAMP)
	@echo "== demo 1 of 2: grader check reference/solutions (correct shaders: exit status 0 expected)"
	@$(BIN)/grader check reference/solutions; status=$$?; \
	if [ $$status -eq 0 ]; then echo "== demo 1 of 2: exit status 0, as expected"; \
	else echo "== demo 1 of 2: exit status $$status, expected 0"; exit 1; fi
	@echo
	@echo "== demo 2 of 2: grader check examples/typical_mistakes (one classic mistake per assignment: exit status 1 expected)"
	@$(BIN)/grader check examples/typical_mistakes; status=$$?; \
	if [ $$status -eq 1 ]; then echo "== demo 2 of 2: exit status 1, as expected (the shaders are wrong on purpose)"; \
	else echo "== demo 2 of 2: exit status $$status, expected 1"; exit 1; fi

# mypy first, over grader/ as pyproject.toml's [tool.mypy] says (9 s cold, under 1 s from its cache):
# a type error fails the build before the suite starts.
# Then two processes, each given whole test files (a file's module fixtures are built once): 6 min 25 s
# against 9 min 45 s in one on this 2-core machine (docs/performance.md, "The test suite");
# PYTEST_PARALLEL= runs it in one
PYTEST_PARALLEL ?= -n 2 --dist loadfile
test: $(STAMP)
	$(BIN)/mypy
	$(BIN)/python -m pytest $(PYTEST_PARALLEL)

# the oldest and newest supported Pythons (requires-python >= 3.10; 3.13 the newest the pins have wheels
# for), each in its own .venv-X.Y, the whole suite on each: .ci/run calls this after 'make test'
INTERPRETERS ?= 3.10 3.13
test-interpreters:
	@for v in $(INTERPRETERS); do bash scripts/test_interpreter.sh $$v || exit 1; done

references: $(STAMP)
	$(BIN)/grader reference build

verify: $(STAMP)
	$(BIN)/grader reference verify

bench: $(STAMP)
	$(BIN)/grader bench --quick --out build/bench

# opt-in, slow (minutes), root only: the Gradescope and PrairieLearn bundles' real setup.sh and
# entrypoints on a fresh debootstrap minbase Debian 12 root (docs/batch-grading.md). Run it before
# every change to grader/deploy/ or grader/export/.
clean-machine-test: $(STAMP)
	bash scripts/clean_machine_test.sh

# opt-in, minutes, root only: a class on a real one-node Slurm on this machine (munged, slurmctld, slurmd
# from Debian's packages, installed when absent): scripts/slurm/grade_class.sbatch as an array, one shard
# per task, then scripts/slurm/merge_class.sbatch after it; the merged gradebook must equal one local run
# (docs/batch-grading.md, "A class on Slurm"). Run it before every change to scripts/slurm/, --shard or merge.
cluster-test: $(STAMP)
	PYTHON=$(BIN)/python bash scripts/cluster_test.sh

clean:
	rm -rf $(VENV) .venv-3.* build *.egg-info .mypy_cache
