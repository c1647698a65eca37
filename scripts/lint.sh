#!/usr/bin/env bash
# The checks of CONTRIBUTING.md that a tool can make: clang-format and clang-tidy (naming and a few
# cheap checks, .clang-tidy) on the C++ code, ruff on the Python code, mypy's stubtest on the
# compiled dynbal against python/dynbal/_dynbal.pyi. Fails when any of them finds something.
#
#   scripts/lint.sh              everything (CI: scripts/test.sh runs it after install.sh)
#   scripts/lint.sh FILE...      clang-format, clang-tidy and ruff on these files only (no stubtest)
#
# clang-tidy reads the compile commands of build/lint, configured here (not built). stubtest
# imports the dynbal that $PYTHON imports (.venv's, installed by scripts/install.sh; or, e.g.,
# PYTHONPATH=build/release/python for a developer build) and needs mypy there.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
py=${PYTHON:-$root/.venv/bin/python}
jobs=${JOBS:-2}
failed=()

# The files to check: the arguments, or every C++ and Python source of the tree.
cxx_files=() py_files=()
if (($#)); then
  for f in "$@"; do
    case "$f" in
      *.cpp | *.hpp) cxx_files+=("$f") ;;
      *.py | *.pyi) py_files+=("$f") ;;
    esac
  done
else
  mapfile -t cxx_files < <(find include src python/src tests benchmarks -name '*.cpp' -o -name '*.hpp' | sort)
  mapfile -t py_files < <(find python tests/python -name '*.py' -o -name '*.pyi' | sort)
  py_files+=(benchmarks/*.py scripts/*.py examples/*.py)
fi

if ((${#cxx_files[@]})); then
  echo "==> clang-format (${#cxx_files[@]} files)"
  clang-format --dry-run --Werror "${cxx_files[@]}" || failed+=(clang-format)

  # Translation units of src/ and python/src; their headers (ours only) are checked through them.
  tus=() headers=()
  for f in "${cxx_files[@]}"; do
    case "$f" in
      src/*.cpp | python/src/*.cpp) tus+=("$root/$f") ;;
      *.hpp) headers+=("$root/$f") ;;
    esac
  done
  if (($#)); then
    header_filter="^($(printf '%s\n' "${headers[@]}" | sed 's/[.+]/\\&/g' | paste -sd'|'))$"
  else
    header_filter="^$root/(include|src|python/src)/"
  fi
  if ((${#tus[@]})); then
    echo "==> clang-tidy (${#tus[@]} translation units)"
    cmake -S . -B build/lint -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_EXPORT_COMPILE_COMMANDS=ON \
      -DDBM_BUILD_TESTS=OFF -DDBM_BUILD_BENCHMARKS=OFF -DDBM_BUILD_PYTHON=ON -DPython_EXECUTABLE="$py" \
      -Dpybind11_DIR="$("$py" -m pybind11 --cmakedir)" >/dev/null
    # run-clang-tidy takes regular expressions for the files: anchor each path.
    file_regexes=()
    for tu in "${tus[@]}"; do file_regexes+=("^$(sed 's/[.+]/\\&/g' <<<"$tu")$"); done
    run-clang-tidy -quiet -p build/lint -j "$jobs" -header-filter="$header_filter" "${file_regexes[@]}" \
      >build/lint/clang-tidy.log 2>&1 || failed+=(clang-tidy)
    sed 's/\x1b\[[0-9;]*m//g' build/lint/clang-tidy.log | grep -E 'warning:|error:' | sed "s|$root/||" | sort -u || true
  fi
fi

if ((${#py_files[@]})); then
  echo "==> ruff check (${#py_files[@]} files)"
  "$py" -m ruff check --quiet --output-format concise "${py_files[@]}" || failed+=(ruff)
fi

if ((!$#)); then
  echo "==> stubtest dynbal"
  # pyproject.toml's [tool.mypy] (stubtest reads no configuration file unless told): the same
  # settings as `mypy` from the root, e.g. for the untyped mpl_toolkits that plan_figure imports.
  "$py" -m mypy.stubtest dynbal --allowlist python/stubtest_allowlist.txt --mypy-config-file pyproject.toml \
    --concise || failed+=(stubtest)
fi

# Every stage is enforced. Stages listed in LINT_ADVISORY (e.g. LINT_ADVISORY="clang-tidy" for a
# work-in-progress branch) report their findings without failing the run.
advisory=" ${LINT_ADVISORY-} "
fatal=()
for stage in ${failed[@]+"${failed[@]}"}; do
  if [[ "$advisory" == *" $stage "* ]]; then
    echo "lint: $stage has findings (advisory, see above)"
  else
    fatal+=("$stage")
  fi
done
if ((${#fatal[@]})); then
  echo "lint: FAILED (${fatal[*]})"
  exit 1
fi
echo "lint: ok"
