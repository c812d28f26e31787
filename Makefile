# Two commands for a newcomer: `make demo` and `make test`. Both build .venv themselves.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: demo test venv clean references verify bench

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[test,bench]'
	touch $(STAMP)

venv: $(STAMP)

# Each run is labelled and its exit status printed beside the one expected; make fails if one differs.
demo: $(STAMP)
	@echo "== demo 1 of 2: grader check examples/reference_solution (correct shaders: exit status 0 expected)"
	@$(BIN)/grader check examples/reference_solution; status=$$?; \
	if [ $$status -eq 0 ]; then echo "== demo 1 of 2: exit status 0, as expected"; \
	else echo "== demo 1 of 2: exit status $$status, expected 0"; exit 1; fi
	@echo
	@echo "== demo 2 of 2: grader check examples/typical_mistakes (one classic mistake per assignment: exit status 1 expected)"
	@$(BIN)/grader check examples/typical_mistakes; status=$$?; \
	if [ $$status -eq 1 ]; then echo "== demo 2 of 2: exit status 1, as expected (the shaders are wrong on purpose)"; \
	else echo "== demo 2 of 2: exit status $$status, expected 1"; exit 1; fi

test: $(STAMP)
	$(BIN)/python -m pytest

references: $(STAMP)
	$(BIN)/grader reference build

verify: $(STAMP)
	$(BIN)/grader reference verify

bench: $(STAMP)
	$(BIN)/grader bench --quick --out build/bench

clean:
	rm -rf $(VENV) build *.egg-info
