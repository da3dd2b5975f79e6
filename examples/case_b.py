#!/usr/bin/env python3
"""Case B of the paper from Python: solve it, plot the orbit in 3-D and the Pareto front, and
compare two wind speeds (docs/python.md).

    PYTHONPATH=build/python /usr/bin/python3 examples/case_b.py --intervals 10 --out case_b_py

The figures need matplotlib (Debian: apt-get install python3-matplotlib); without it the
script solves and prints and draws nothing. The paper's grid is ``--intervals 40`` (about 20 s
of CPU time per solve; docs/solver.md, "Measured figures"); 20 intervals take about 13 s. On 10
the mesh continuation is off (its coarse grid is 10 intervals), so a solve takes about as long
as on 40 (23 s; docs/tutorial.md). ctest runs this script on a coarse grid (``--intervals 8
--radii 1``). The same steps, cell by cell: examples/case_b.ipynb.
"""

from __future__ import annotations

import argparse
from pathlib import Path

try:
    import matplotlib

    matplotlib.use("Agg")  # files only; drop this line for interactive windows
    import matplotlib.pyplot as plt
except ImportError:  # the solves and the printout still run
    plt = None

import awefarm  # noqa: E402


def plot_orbit(sol: awefarm.Solution, path: Path) -> None:
    """The two aircraft and the tether node over one period, in 3-D, with the tethers at t = 0."""
    fig = plt.figure(figsize=(7, 6))
    ax = fig.add_subplot(projection="3d")
    for node, label in (("q21", "aircraft 21"), ("q31", "aircraft 31"), ("q10", "tether node 10")):
        q = sol.x[node]  # (n, 3) [m]
        ax.plot(q[:, 0], q[:, 1], q[:, 2], label=label)
    q10, q21, q31 = sol.x["q10"][0], sol.x["q21"][0], sol.x["q31"][0]
    ax.plot([0, q10[0]], [0, q10[1]], [0, q10[2]], "k-", lw=0.8, label="tethers at t = 0")
    for q in (q21, q31):
        ax.plot([q10[0], q[0]], [q10[1], q[1]], [q10[2], q[2]], "k-", lw=0.8)
    ax.set_xlabel("x [m] (downwind)")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.set_title(f"{sol.name}: P = {sol.average_power_W / 1e3:.1f} kW, R = {sol.radius_m:.1f} m")
    ax.legend(loc="upper left")
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_front(front: dict, path: Path) -> None:
    """Paper Fig. 4: power density against power per wing area along R."""
    pts = [p for p in front["points"] if p["converged"]]
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot([p["power_per_wing_area_kW_per_m2"] for p in pts],
            [p["power_density_MW_per_km2"] for p in pts], "o-")
    for p in pts:
        ax.annotate(f"R = {p['radius_m']:.0f} m", (p["power_per_wing_area_kW_per_m2"],
                                                   p["power_density_MW_per_km2"]), fontsize=7)
    ax.set_xlabel("power per wing area P_S [kW/m²]")
    ax.set_ylabel("power density PD [MW/km²]")
    ax.set_title(f"Pareto front of {front['name']}")
    ax.grid(True)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_wind_speeds(solutions: dict[float, awefarm.Solution], path: Path) -> None:
    """Power over one period at two reference wind speeds."""
    fig, ax = plt.subplots(figsize=(6, 4))
    for u, sol in solutions.items():
        ax.plot(sol.time / sol.period_s, sol.outputs["power"] / 1e3,
                label=f"u_ref = {u:g} m/s: P = {sol.average_power_W / 1e3:.1f} kW")
    ax.set_xlabel("t / T")
    ax.set_ylabel("power [kW]")
    ax.legend()
    ax.grid(True)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--intervals", type=int, default=10, help="collocation intervals (paper: 40)")
    ap.add_argument("--radii", default="3", help="Pareto radii: auto, a count N, FROM:TO:STEP")
    ap.add_argument("--jobs", type=int, default=None, help="solves at once (default: cores)")
    ap.add_argument("--winds", type=float, nargs=2, default=(8.0, 12.0),
                    help="two reference wind speeds at 100 m [m/s]")
    ap.add_argument("--out", type=Path, default=Path("case_b_py"))
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)

    # 1. Solve case B and write the files of `awefarm solve` (solution.json, trajectory.csv,
    #    nlp_point.json, figures).
    scenario = awefarm.paper_case("B", intervals=args.intervals)
    sol = awefarm.solve(scenario, progress=awefarm.ProgressPrinter()).raise_for_status()
    print(sol)
    sol.save(args.out / "solution")
    if plt:
        plot_orbit(sol, args.out / "orbit_3d.png")

    # 2. The Pareto front (`awefarm pareto`): the PD optimum again as its seed, then fixed,
    #    larger R, each warm-started from the previous point; the folder is the command's.
    front = awefarm.pareto(scenario, radii=args.radii, jobs=args.jobs, out=args.out / "pareto")
    for p in front["points"]:
        print(f"  R = {p['radius_m']:7.2f} m  PD = {p['power_density_MW_per_km2']:6.3f} MW/km²  "
              f"P_S = {p['power_per_wing_area_kW_per_m2']:6.3f} kW/m²  {p['status']}")
    if plt:
        plot_front(front, args.out / "pareto.png")

    # 3. Two wind speeds, solved at the same time in two threads (the GIL is released).
    from concurrent.futures import ThreadPoolExecutor

    cases = {u: awefarm.paper_case("B", intervals=args.intervals, u_ref=u) for u in args.winds}
    with ThreadPoolExecutor(max_workers=2) as ex:
        futures = {u: ex.submit(awefarm.solve, sc) for u, sc in cases.items()}
        by_wind = {u: f.result().raise_for_status() for u, f in futures.items()}
    for u, s in by_wind.items():
        print(f"  u_ref = {u:g} m/s: P = {s.average_power_W / 1e3:.2f} kW, R = {s.radius_m:.1f} m,"
              f" PD = {s.power_density_W_per_m2:.2f} MW/km², a = {s.induction_factor:.3f}")
    if plt:
        plot_wind_speeds(by_wind, args.out / "wind_speeds.png")
        print(f"figures in {args.out}/")
    else:
        print("matplotlib is not installed (Debian: python3-matplotlib): no figures drawn")


if __name__ == "__main__":
    main()
