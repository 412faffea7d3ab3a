#!/usr/bin/env bash
# Check the distribution: from a fresh clone of HEAD, `python -m build` makes an sdist and a
# wheel (the wheel built from the sdist, so a file missing from the sdist breaks it); installing
# the sdist is what `pip install .` does in a fresh clone.  Each is installed, NOT editable,
# into its own fresh venv, and the test suite runs against that installed copy from a
# scratch directory that holds only tests/, conftest.py and pyproject.toml -- no source package is on the
# path (the script checks where `geometry` is imported from).
#
# Usage:  tools/check_dist.sh [wheel|sdist|both]      (default: both)
# Env:    PYTHON (default python3), PYTEST_ARGS (default: -m "not slow and not notebook"),
#         TESTS (default: tests, the whole suite; e.g. "tests/test_io.py tests/test_cli.py"),
#         KEEP=1 keeps the scratch directory.
# Needs the apt libraries of the Makefile (libcdd-dev libgmp-dev) and network access to PyPI
# (or a pip cache) for the dependencies.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
PYTHON=${PYTHON:-python3}
WHICH=${1:-both}
PYTEST_ARGS=${PYTEST_ARGS:-'-m "not slow and not notebook"'}
TESTS=${TESTS:-tests}
WORK=$(mktemp -d -t tripoly-dist-XXXXXX)
[ "${KEEP:-0}" = 1 ] || trap 'rm -rf "$WORK"' EXIT
unset PYTHONPATH

echo "== fresh clone of HEAD ($(git rev-parse --short HEAD)); build (sdist, then the wheel from the sdist)"
git clone -q "$ROOT" "$WORK/clone"   # committed files only: nothing untracked leaks in
$PYTHON -m venv "$WORK/build-venv"
"$WORK/build-venv/bin/python" -m pip install -q --upgrade pip build
"$WORK/build-venv/bin/python" -m build --outdir "$WORK/dist" "$WORK/clone" >"$WORK/build.log" 2>&1 \
  || { tail -30 "$WORK/build.log"; exit 1; }
ls -l "$WORK/dist"
sdist=$(ls "$WORK"/dist/*.tar.gz)
wheel=$(ls "$WORK"/dist/*.whl)

# the wheel holds exactly the five packages (and their metadata)
tops=$("$WORK/build-venv/bin/python" - "$wheel" <<'EOF'
import sys, zipfile
names = zipfile.ZipFile(sys.argv[1]).namelist()
print(" ".join(sorted({n.split("/")[0] for n in names if not n.split("/")[0].endswith(".dist-info")})))
EOF
)
echo "wheel top-level: $tops"
[ "$tops" = "formulations geometry polytopes proofs tripoly" ] || { echo "unexpected top-level entries"; exit 1; }

check() {  # $1 = label, $2 = what to pip install, $3 = the tree whose tests/ and conftest.py run
  local venv="$WORK/venv-$1" run="$WORK/run-$1" src="$3"
  echo "== $1: fresh venv, pip install $(basename "$2")[test]"
  $PYTHON -m venv "$venv"
  "$venv/bin/python" -m pip install -q --upgrade pip
  "$venv/bin/python" -m pip install -q "$2[test]"
  mkdir -p "$run"
  cp -r "$src/tests" "$run/tests"
  cp "$src/conftest.py" "$run/"
  cp "$ROOT/pyproject.toml" "$run/"   # the pytest configuration (markers, warnings)
  cd "$run"
  where=$("$venv/bin/python" -c 'import geometry, tripoly; print(geometry.__file__)')
  case "$where" in
    "$venv"/*) echo "geometry imported from $where";;
    *) echo "geometry imported from $where, not from the venv"; exit 1;;
  esac
  "$venv/bin/tripoly" --version
  "$venv/bin/tripoly" triangulations pentagon-center --count
  # the test suite (notebooks and the source-tree-only checks need a clone) and the
  # doctests of the installed modules
  eval "\"$venv/bin/python\" -m pytest -q -p no:cacheprovider --doctest-modules \
    --ignore=tests/test_notebooks.py $PYTEST_ARGS $TESTS"
  "$venv/bin/python" -m pytest -q -p no:cacheprovider --doctest-modules \
    --pyargs geometry polytopes formulations proofs tripoly
  cd "$ROOT"
}

# the sdist's own copy of the tests (MANIFEST.in) runs against the installed sdist
mkdir -p "$WORK/sdist-tree"
tar xzf "$sdist" -C "$WORK/sdist-tree" --strip-components=1
case "$WHICH" in
  wheel) check wheel "$wheel" "$WORK/clone";;
  sdist) check sdist "$sdist" "$WORK/sdist-tree";;
  both) check wheel "$wheel" "$WORK/clone"; check sdist "$sdist" "$WORK/sdist-tree";;
  *) echo "usage: $0 [wheel|sdist|both]"; exit 2;;
esac
echo "== distribution OK"
