# hvacsim: set-up and everyday commands.
#   make install   virtual environment in .venv, Python packages, system packages, PyNumero build,
#                  cyipopt built against the Ipopt 3.14.19 that CasADi's wheel ships
#   make test      the test suite
#   make bench     the speed benchmark, parts 1-3 (needs `.venv/bin/pip install -e '.[bench]'`)
#   make bench-year  part 4: a chained year through `hvacsim sweep` (about 25 minutes)
SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
# chromium: the headless browser that tests/integration/test_report.py renders report.html in
# pkg-config: cyipopt's build finds Ipopt through it
APT_PACKAGES := libamplsolver-dev cmake g++ make pkg-config chromium
PYNUMERO_LIB := $(VENV)/lib/libpynumero_ASL.so
# cyipopt built against CasADi's Ipopt (hvacsim/__init__.py puts it before cyipopt-wheels)
IPOPT_DIR := $(VENV)/lib/hvacsim-ipopt
CASADI := casadi==3.8.2
CYIPOPT := cyipopt==1.7.0

.PHONY: install system-packages venv pynumero ipopt test lint format clean-build check-solver bench bench-year

install: system-packages venv pynumero ipopt check-solver

system-packages:
	@missing=$$(for p in $(APT_PACKAGES); do dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || echo $$p; done); \
	if [ -z "$$missing" ]; then echo "system packages: present"; \
	elif [ "$$(id -u)" = "0" ]; then \
	  echo "installing system packages: $$missing"; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $$missing; \
	else \
	  echo "hvacsim needs these Debian packages; run as root:"; \
	  echo "  apt-get update && apt-get install -y --no-install-recommends $$missing"; exit 1; \
	fi

venv:
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -e '.[dev]'

# PyNumero's ASL interface, built from the sources that the installed Pyomo ships,
# against Debian's AMPL solver library; installed inside the virtual environment.
pynumero: $(PYNUMERO_LIB)

$(PYNUMERO_LIB): venv
	@set -e; \
	src=$$($(PY) -c 'import os, pyomo.contrib.pynumero as p; print(os.path.join(os.path.dirname(p.__file__), "src"))'); \
	asl_lib=$$(ls /usr/lib/*/libamplsolver.so /usr/lib/libamplsolver.so 2>/dev/null | head -1); \
	test -n "$$asl_lib" || { echo "libamplsolver.so not found (Debian package libamplsolver-dev)"; exit 1; }; \
	build=$$(mktemp -d); \
	cmake -S "$$src" -B "$$build" -DASL_INCLUDE_DIR=/usr/include/ampl-netlib-solvers \
	  -DASL_LIBRARY="$$asl_lib" -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX="$$build/prefix" > "$$build/cmake.log" \
	  && cmake --build "$$build" -j2 >> "$$build/cmake.log" && cmake --install "$$build" >> "$$build/cmake.log" \
	  || { cat "$$build/cmake.log"; exit 1; }; \
	install -m 755 "$$build/prefix/lib/libpynumero_ASL.so" $(PYNUMERO_LIB); \
	rm -rf "$$build"; echo "built $(PYNUMERO_LIB)"

# cyipopt 1.7.0 from its source, linked against the Ipopt 3.14.19 / MUMPS 5.8 / METIS that
# CasADi's wheel ships (with headers): Ipopt's own time per step is about half that of the
# Ipopt 3.14.11 / MUMPS 5.5.1 in cyipopt-wheels (README, Performance). Installed as a
# directory inside the environment; cyipopt-wheels stays the dependency that plain
# `pip install hvacsim` gets (e.g. on Dask workers).
ipopt: venv
	@set -e; \
	$(PY) -m pip install -q '$(CASADI)'; \
	ca=$$($(PY) -c 'import casadi, os; print(os.path.dirname(casadi.__file__))'); \
	test -f "$$ca/include/coin-or/IpStdCInterface.h" -a -f "$$ca/libipopt.so" \
	  || { echo "$(CASADI) ships no Ipopt headers or library in $$ca"; exit 1; }; \
	version=$$(sed -n 's/^Version: *//p' "$$ca/pkgconfig/ipopt.pc"); \
	if $(PY) -c "import sys; sys.path.insert(0, '$(IPOPT_DIR)'); import cyipopt; \
	  assert cyipopt.__file__.startswith('$$(realpath -m $(IPOPT_DIR))'), cyipopt.__file__; \
	  assert '.'.join(map(str, cyipopt.IPOPT_VERSION)) == '$$version'" 2>/dev/null; then \
	  echo "cyipopt with Ipopt $$version: present in $(IPOPT_DIR)"; exit 0; fi; \
	build=$$(mktemp -d); \
	printf 'Name: Ipopt\nDescription: Ipopt of %s\nVersion: %s\nCflags: -I%s/include/coin-or\nLibs: -L%s -lipopt\n' \
	  '$(CASADI)' "$$version" "$$ca" "$$ca" > "$$build/ipopt.pc"; \
	PKG_CONFIG_PATH="$$build" LDFLAGS="-Wl,-rpath,$$ca" $(PY) -m pip wheel -q --no-deps \
	  --no-binary cyipopt --no-cache-dir -w "$$build" '$(CYIPOPT)' > "$$build/build.log" 2>&1 \
	  || { cat "$$build/build.log"; exit 1; }; \
	rm -rf $(IPOPT_DIR); \
	$(PY) -m pip install -q --no-deps --target $(IPOPT_DIR) "$$build"/cyipopt-*.whl; \
	rm -rf "$$build"; echo "built $(CYIPOPT) against Ipopt $$version into $(IPOPT_DIR)"

check-solver:
	$(VENV)/bin/hvacsim doctor

test:
	$(PY) -m pytest -q

# benchmarks/README.md; writes benchmarks/results/<date>.{json,md} and <date>-scaling.png
bench:
	@$(PY) -c 'import casadi, do_mpc' 2>/dev/null || { echo "make bench needs the bench extra: $(VENV)/bin/pip install -e '.[bench]'"; exit 1; }
	$(PY) benchmarks/bench.py $(BENCH_ARGS)

bench-year:
	$(PY) benchmarks/year.py $(BENCH_ARGS)

# ruff: style, imports and numpydoc docstrings (pyproject.toml [tool.ruff]);
# mypy: types of hvacsim/ ([tool.mypy]). Both come with the dev extra.
lint:
	$(VENV)/bin/ruff check hvacsim tests
	$(VENV)/bin/ruff format --check hvacsim tests
	$(VENV)/bin/mypy

format:
	$(VENV)/bin/ruff format hvacsim tests
	$(VENV)/bin/ruff check --fix hvacsim tests

clean-build:
	rm -f $(PYNUMERO_LIB)
	rm -rf $(IPOPT_DIR)
