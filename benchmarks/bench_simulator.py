"""Simulator speed against the dense MNA reference (same as ``nwnbook bench``).

Run: ``OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/bench_simulator.py [--json] ...``
"""

from __future__ import annotations

import sys

from nwnbook.cli import main

if __name__ == "__main__":
    raise SystemExit(main(["bench", *sys.argv[1:]]))
