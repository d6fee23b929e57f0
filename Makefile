# megarover: the two set-up commands of the README are `make demo` and `make test`.
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
HOST_BUILD := build/host
JOBS ?= 2

.PHONY: demo test venv install host-test avr-check py-test lint bench clean fuzz

$(VENV)/.created:
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet "scikit-build-core>=0.10" "nanobind>=2.0"
	touch $@

venv: $(VENV)/.created

# Editable install with a persistent build folder: re-running it only rebuilds what changed.
install: venv
	$(PY) -m pip install --quiet --no-build-isolation $(PIP_BUILD_FLAGS) -e ".[test]"

demo: install
	$(VENV)/bin/megarover model --left 80 --right 150 --plot out/model.png

host-test:
	cmake -S . -B $(HOST_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Debug > /dev/null
	cmake --build $(HOST_BUILD) -j $(JOBS)
	ctest --test-dir $(HOST_BUILD) --output-on-failure

# firmware/core must compile for the ATmega2560 with no heap and no C++ library.
avr-check:
	firmware/avr/check_core.sh build/avr-core

py-test: install
	$(VENV)/bin/pytest -q

lint: install
	$(VENV)/bin/ruff check src tests bench

test: host-test avr-check lint py-test

bench: install
	$(PY) bench/bench_plant.py

# libFuzzer (Debian clang) on the NMEA parser and the frame decoder, FUZZ_SECONDS per target.
FUZZ_SECONDS ?= 60
fuzz:
	cmake -S . -B build/fuzz -G Ninja -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
	  -DMEGAROVER_FUZZ=ON -DMEGAROVER_TESTS=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DMEGAROVER_FUZZ_SECONDS=$(FUZZ_SECONDS) > /dev/null
	cmake --build build/fuzz --target run_fuzz

clean:
	rm -rf build out
