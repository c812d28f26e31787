# Two commands for a newcomer: `make demo` and `make test`. Both build .venv themselves.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: demo test venv clean references verify bench clean-machine-test test-interpreters

$(STAMP): pyproject.toml requirements.txt
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[test,bench]'
	touch $(STAMP)

venv: $(STAMP)

demo: $(STAMP)
	$(BIN)/grader check examples/reference_solution ; \
	$(BIN)/grader check examples/typical_mistakes ; \
	echo "(exit status 1 above is expected: examples/typical_mistakes holds wrong shaders)"

test: $(STAMP)
	$(BIN)/python -m pytest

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

clean:
	rm -rf $(VENV) .venv-3.* build *.egg-info
