#!/usr/bin/env bash
# Bench: set up bench/.venv (the package plus MoviePy, which is no dependency of the
# package), then measure the render against MoviePy and ffmpeg's concat demuxer.
# Run by hand: bash bench/run.sh [--repeats N] [--font FILE]
set -euo pipefail
cd "$(dirname "$0")"
PYTHON=${PYTHON:-python3}
if [ ! -x .venv/bin/python ] || [ ../pyproject.toml -nt .venv/.installed ]; then
    "$PYTHON" -m venv .venv
    .venv/bin/pip install --quiet -e .. 'moviepy==2.2.1' > .venv/install.log 2>&1
    touch .venv/.installed
fi
exec .venv/bin/python bench.py "$@"
