#!/usr/bin/env python3
"""A whole power curve, timed per point and in all (docs/solver.md "Benchmarks",
docs/powercurve.md "Predicted step").

    bench/powercurve_bench.py [--awefarm build/bin/awefarm] [--out DIR] [--keep] \
        [--compare DIR] -- SCENARIO POWERCURVE-OPTIONS...

runs `awefarm powercurve SCENARIO POWERCURVE-OPTIONS... --out DIR` (unless DIR already holds a
finished curve and no options follow `--`: then it only reads it) and prints per speed how the
point was solved (its path), the iterations, solve and wall time of each of its runs (the design
point, the predicted step, the two steps) and the point's PD; then the totals and the sweep's wall
time. With --compare DIR2 (another finished curve of the same speeds) it adds that curve's
iterations and PD and the relative PD difference. Iteration counts are deterministic; wall times
depend on the machine's load (`uptime` is printed before and after).

Example (B's free curve on the paper grid, the measurement of docs/powercurve.md):
    OPENBLAS_NUM_THREADS=1 bench/powercurve_bench.py --out /tmp/pc -- \
        scenarios/paper_case_B.toml --radius free --wind-speeds 4:16:1 --jobs 2
"""
import argparse
import glob
import json
import os
import subprocess
import sys
import time


def runs_of(folder, u):
    """(suffix, run.json, solution.json) of every run folder of speed u."""
    out = []
    for d in sorted(glob.glob(os.path.join(folder, "points", "u_%07.3f*" % u))):
        if not os.path.isdir(d) or not os.path.exists(os.path.join(d, "run.json")):
            continue
        with open(os.path.join(d, "run.json")) as f:
            run = json.load(f)
        sol = {}
        if os.path.exists(os.path.join(d, "solution.json")):
            with open(os.path.join(d, "solution.json")) as f:
                sol = json.load(f)
        out.append((os.path.basename(d)[len("u_000.000"):] or "(point)", run, sol))
    return out


def curve(folder):
    with open(os.path.join(folder, "powercurve.json")) as f:
        doc = json.load(f)
    points = {}
    for p in doc["points"]:
        u = p["wind_speed_m_per_s"]
        runs = runs_of(folder, u)
        points[u] = {
            "point": p,
            "runs": runs,
            "iterations": sum(s.get("total_iterations", 0) for _, _, s in runs),
            "solve": sum(s.get("solve_time_s", 0.0) for _, _, s in runs),
            "wall": sum(r.get("wall_time_s", 0.0) for _, r, _ in runs),
        }
    return doc, points


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--awefarm", default=os.path.join("build", "bin", "awefarm"))
    ap.add_argument("--out", default="awefarm-out/powercurve_bench")
    ap.add_argument("--compare", help="another finished curve folder to compare with")
    ap.add_argument("powercurve", nargs=argparse.REMAINDER,
                    help="-- SCENARIO and the options of awefarm powercurve")
    a = ap.parse_args()
    args = [x for x in a.powercurve if x != "--"]
    wall = None
    if args:
        cmd = [a.awefarm, "--quiet", "powercurve", *args, "--out", a.out]
        print("load before:", os.getloadavg())
        t0 = time.monotonic()
        rc = subprocess.run(cmd).returncode
        wall = time.monotonic() - t0
        print("load after:", os.getloadavg())
        if rc != 0:
            print(f"awefarm powercurve exited with {rc}", file=sys.stderr)
            return rc
    doc, pts = curve(a.out)
    ref = curve(a.compare)[1] if a.compare else None
    head = f"{'u':>5} {'path':<44} {'iter':>5} {'solve s':>8} {'wall s':>7} {'PD W/m2':>11}"
    if ref:
        head += f" | {'ref iter':>8} {'ref PD':>11} {'rel PD':>9}"
    print(head)
    total = {"iterations": 0, "solve": 0.0, "wall": 0.0}
    converged = verified = 0
    for u in sorted(pts):
        q = pts[u]
        p = q["point"]
        converged += bool(p["converged"])
        verified += p.get("verified") is True
        pd = p["power_density_MW_per_km2"]
        for k in total:
            total[k] += q[k]
        line = (f"{u:5.1f} {str(p.get('path', ''))[:44]:<44} {q['iterations']:5d} "
                f"{q['solve']:8.1f} {q['wall']:7.1f} {pd if pd is not None else float('nan'):11.7f}")
        if ref and u in ref:
            rp = ref[u]["point"]["power_density_MW_per_km2"]
            rel = (pd - rp) / rp if pd is not None and rp else float("nan")
            line += f" | {ref[u]['iterations']:8d} {rp if rp is not None else float('nan'):11.7f} {rel:+9.2e}"
        print(line)
        for name, run, sol in q["runs"]:
            print(f"{'':5} {'  ' + name:<44} {sol.get('total_iterations', 0):5d} "
                  f"{sol.get('solve_time_s', 0.0):8.1f} {run.get('wall_time_s', 0.0):7.1f}  "
                  f"{run.get('outcome', '')}")
    print(f"{len(pts)} speeds, {converged} converged, {verified} verified; "
          f"{total['iterations']} iterations, {total['solve']:.0f} s of solve, "
          f"{total['wall']:.0f} s of run wall time in all"
          + (f"; sweep wall {wall:.0f} s" if wall is not None else ""))
    if ref:
        print(f"compared curve: {sum(r['iterations'] for r in ref.values())} iterations")
    return 0


if __name__ == "__main__":
    sys.exit(main())
