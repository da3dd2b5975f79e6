#!/usr/bin/env python3
"""Python overhead against the CLI for one solve (docs/python.md "Overhead").

    OPENBLAS_NUM_THREADS=1 PYTHONPATH=build/python /usr/bin/python3 bench/python_overhead.py \
        [--cli build/bin/awefarm] [--intervals 10] [--repeat 3]

Solves the same scenario (paper case B, written to a TOML file) with `awefarm solve --quiet`
and with `awefarm.solve(...)` + `Solution.save(...)` (the same files), alternating, and prints
the median wall times. Both report the library's own build + solve time (solution.json), so the
difference between wall time and library time is what each front end adds: process start,
scenario reading, result conversion (numpy arrays, dicts) and file writing.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import awefarm


def library_time(solution_json: Path) -> float:
    doc = json.loads(solution_json.read_text())
    return doc["build_time_s"] + doc["solve_time_s"]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--cli", default=str(Path(__file__).resolve().parents[1] / "build/bin/awefarm"))
    ap.add_argument("--intervals", type=int, default=10)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()

    with tempfile.TemporaryDirectory() as tmp_s:
        tmp = Path(tmp_s)
        scenario = tmp / "case_B.toml"
        awefarm.paper_case("B", intervals=args.intervals).save(scenario)
        rows: dict[str, list[tuple[float, float]]] = {"cli": [], "python": [], "python solve": []}
        for i in range(args.repeat):
            out = tmp / f"cli{i}"
            t0 = time.perf_counter()
            subprocess.run([args.cli, "--quiet", "solve", str(scenario), "--out", str(out)],
                           check=True, stdout=subprocess.DEVNULL)
            rows["cli"].append((time.perf_counter() - t0, library_time(out / "solution.json")))

            out = tmp / f"py{i}"
            t0 = time.perf_counter()
            sol = awefarm.solve(awefarm.Scenario.load(scenario))
            t1 = time.perf_counter()
            sol.save(out)
            t2 = time.perf_counter()
            lib = sol.build_time_s + sol.solve_time_s
            rows["python"].append((t2 - t0, lib))
            rows["python solve"].append((t1 - t0, lib))
            assert sol.succeeded, sol.status

        print(f"paper case B, {args.intervals} intervals, median of {args.repeat} "
              f"(Python {sys.version.split()[0]})")
        print(f"  {'front end':<34} {'wall [s]':>9} {'library [s]':>12} {'added [s]':>10}")
        for name, label in (("cli", "awefarm solve (process, files)"),
                            ("python", "awefarm.solve + Solution.save"),
                            ("python solve", "awefarm.solve only (no files)")):
            wall = statistics.median(w for w, _ in rows[name])
            lib = statistics.median(l for _, l in rows[name])
            print(f"  {label:<34} {wall:9.3f} {lib:12.3f} {wall - lib:10.3f}")


if __name__ == "__main__":
    main()
