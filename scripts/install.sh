#!/usr/bin/env bash
# Installs everything dbm needs on Debian 12 (run as root): system packages, then a Python
# virtual environment in .venv with the test/benchmark dependencies and dynbal itself.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(build-essential cmake ninja-build pkg-config git
  libeigen3-dev libcgal-dev libgmp-dev libmpfr-dev libqhull-dev libcdd-dev
  catch2 libbenchmark-dev liburdfdom-dev coinor-libipopt-dev libblas-dev liblapack-dev
  colcon python3-colcon-cmake python3-colcon-ros python3-venv
  clang-format clang-tidy ccache
  clang-14 libclang-rt-14-dev  # scripts/fuzz.sh: libFuzzer (libclang_rt.fuzzer) with ASan + UBSan
  libegl1 libgl1-mesa-dri libosmesa6)  # headless rendering of `dynbal scenario` (MUJOCO_GL=egl, osmesa fallback)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "==> installing system packages: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq "${missing[@]}" >/dev/null
fi

PY=${PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then
  echo "==> creating .venv"
  "$PY" -m venv .venv
fi
.venv/bin/python -m pip install -q --upgrade pip
echo "==> installing Python test/benchmark dependencies"
# pycddlib builds against Debian's cddlib, whose headers live in /usr/include/cddlib.
CFLAGS="-I/usr/include/cddlib ${CFLAGS:-}" .venv/bin/python -m pip install -q -r requirements-dev.txt
echo "==> building and installing dynbal (pip install .)"
.venv/bin/python -m pip install -q --no-build-isolation .
echo "==> environment ready: $(.venv/bin/python -c 'import dynbal; print("dynbal", dynbal.__version__)')"
