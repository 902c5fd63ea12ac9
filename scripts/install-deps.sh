#!/usr/bin/env bash
# Installs the Debian 12 packages biped needs to build, test, benchmark and plot.
# Idempotent: does nothing (and needs no network) when everything is already there.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev        # fixed-size linear algebra for the 5-DOF model
  libyaml-cpp-dev      # scenario files
  libcli11-dev         # command-line parsing
  nlohmann-json3-dev   # JSON output (summary.json, biped model)
  libfmt-dev           # formatting of tables and messages
  libgtest-dev         # unit tests
  libbenchmark-dev     # benchmarks
  gnuplot-nox          # PNG/SVG/GIF figures (pngcairo, svg, gif terminals)
  libpagmo-dev         # biped tune's optimisers (PSO, CMA-ES, SADE, NSGA-II)
  libssl-dev           # OpenSSL's libcrypto: SHA-256 of campaign and tune files
  libsundials-dev      # sim.integrator: cvode_bdf (CVODE's error-controlled BDF; ~550 MB with its MPI/PETSc dependencies)
  coinor-libipopt-dev  # biped design's nonlinear programs (IPOPT with MUMPS)
  libboost-dev         # Boost.Odeint, the dopri5 candidate of tools/analysis/integrator_choice.cpp
  clang libclang-rt-14-dev  # sanitizer and fuzzer builds
  clang-format         # scripts/format_check.sh (CI) against .clang-format
  # The Python package (python/, docs/PYTHON.md) and its tests and examples
  pybind11-dev python3-dev python3-numpy python3-venv python3-pip python3-setuptools python3-wheel
  python3-pytest python3-pandas python3-distributed python3-matplotlib python3-scipy
  chromium             # biped view's browser test (headless, driven over --remote-debugging-pipe; no npm package)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
