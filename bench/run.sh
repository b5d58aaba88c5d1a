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
# Time the package as pip installs it, with its bytecode compiled and cached: a shell
# that sets PYTHONDONTWRITEBYTECODE would otherwise recompile every module each run.
unset PYTHONDONTWRITEBYTECODE
.venv/bin/python -m compileall -q ../afterimage_video
exec .venv/bin/python bench.py "$@"
