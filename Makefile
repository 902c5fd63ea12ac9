# Two entry points for a fresh Debian 12 clone (see README):
#   make run   -> installs dependencies, builds the Release CLI only, runs the paper's experiment
#   make test  -> installs dependencies, builds everything (CLI, tests, tools, Python package), runs the whole test suite
#   make python -> the Python package installed into .venv/ (a venv with the system's site packages)
JOBS ?= $(shell nproc)
ARGS ?=

.PHONY: deps configure build run test python bench sanitize fuzz clean docs-check

deps:
	@bash scripts/install-deps.sh

configure: deps
	@cmake --preset release >/dev/null

build: configure
	@cmake --build --preset release -j $(JOBS)

# Only the CLI: the test suite is most of a clean build's time and run needs none of it.
run: configure
	@cmake --build --preset release -j $(JOBS) --target biped
	./build/release/apps/biped/biped $(ARGS)

# Everything, tools/analysis included: the tests need the CLI and biped_tests,
# and this is the only place CI compiles the analysis program.
test: build
	ctest --preset release -j $(JOBS)

# The extension is built in build/release (with the CLI's objects), then
# installed with the pure-Python files by setup.py; offline (--no-index).
PYTHON ?= /usr/bin/python3
python: configure
	@cmake --build --preset release -j $(JOBS) --target _biped
	@test -x .venv/bin/python || $(PYTHON) -m venv --system-site-packages .venv
	BIPED_BUILD_DIR=build/release .venv/bin/python -m pip install -q --no-build-isolation --no-index --no-deps .
	@.venv/bin/python -c "import biped; print('biped', biped.__version__, 'installed in .venv: .venv/bin/python -c \"import biped\"')"

bench: deps
	@cmake --preset bench >/dev/null
	@cmake --build --preset bench -j $(JOBS)
	./build/bench/bench/biped_bench $(ARGS)

sanitize: deps
	@cmake --preset asan >/dev/null
	@cmake --build --preset asan -j $(JOBS)
	ctest --preset asan -j $(JOBS)

clean:
	rm -rf build .venv

# The README's deterministic numbers against the shipped commands' output (also a ctest test).
docs-check: configure
	@cmake --build --preset release -j $(JOBS) --target biped
	/usr/bin/python3 scripts/docs_check.py

# Scenario-loader fuzzers (clang + libFuzzer, ASan + UBSan) in build/fuzz,
# each run for FUZZ_TIME seconds; a crash fails the target (fuzz/run.sh).
# The asan preset builds them too (build/asan/fuzz): FUZZ_BIN_DIR=build/asan/fuzz fuzz/run.sh.
FUZZ_TIME ?= 60
fuzz:
	@bash fuzz/run.sh $(FUZZ_TIME)
