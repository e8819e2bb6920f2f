# Sourced by the command-line benchmarks (bench_reader.sh, bench_8h.sh) after
# `set -euo pipefail`: from the project's root, sets build (first argument,
# default build), work (second argument, default a new temporary folder),
# gyrf and python (the build's Python with numpy), and builds gyrf.
cd "$(dirname "$0")/.."
build=${1:-build}
work=${2:-$(mktemp -d)}
gyrf="$build/tools/gyrf/gyrf"
python=$(cat "$build/python-with-numpy.txt")
[ -n "$python" ] || { echo "$(basename "$0"): the build found no Python with numpy" >&2; exit 1; }
ninja -C "$build" tools/gyrf/gyrf >/dev/null
mkdir -p "$work"
