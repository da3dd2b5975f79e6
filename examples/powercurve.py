#!/usr/bin/env python3
"""Power curves and annual energy from Python (docs/powercurve.md, docs/python.md): case E as a
unit of a built farm (the cylinder fixed) beside case B's PD-optimal design at each speed (the
cylinder free), their power and power density against the wind speed, and the annual energy per
km² at a Weibull site beside the conventional farm.

    PYTHONPATH=build/python /usr/bin/python3 examples/powercurve.py --intervals 10 --out pc_py

The figure needs matplotlib (Debian: apt-get install python3-matplotlib); without it the
script solves and prints and draws nothing. ctest runs it on a coarse grid (``--intervals 8
--speeds 7:8:1``); the paper's grid is ``--intervals 40``.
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


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--intervals", type=int, default=10)
    ap.add_argument("--speeds", default="5:10:1", help="FROM:TO:STEP [m/s]")
    ap.add_argument("--out", type=Path, default=Path("powercurve_py"))
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)

    curves = {}
    for label, radius in (("E", None), ("B", "free")):
        sc = awefarm.paper_case(label, intervals=args.intervals)
        curves[label] = awefarm.powercurve(sc, wind_speeds=args.speeds, radius=radius,
                                           out=args.out / f"case_{label}", verbose=True)

    if plt:
        fig, (ax_p, ax_pd) = plt.subplots(2, 1, figsize=(6, 6), sharex=True)
        for label, doc in curves.items():
            pts = [p for p in doc["points"] if p["converged"]]
            u = [p["wind_speed_m_per_s"] for p in pts]
            ax_p.plot(u, [p["average_power_kW"] for p in pts], "o-",
                      label=f"case {label} ({doc['mode']} cylinder)")
            ax_pd.plot(u, [p["power_density_MW_per_km2"] for p in pts], "o-")
        ax_p.set_ylabel("P̄ [kW]")
        ax_pd.set_ylabel("PD [MW/km²]")
        ax_pd.set_xlabel("u_ref [m/s]")
        ax_p.legend()
        fig.tight_layout()
        fig.savefig(args.out / "powercurves.png", dpi=150)
    else:
        print("matplotlib is not installed (Debian: python3-matplotlib): no figure drawn")

    for label, doc in curves.items():
        an, conv = doc["annual"], doc["conventional"]["sec2_farm"]
        print(f"case {label}: {an['energy_per_unit_MWh']:.1f} MWh/yr per unit, capacity factor "
              f"{an['capacity_factor']:.3f}, {an['energy_per_km2_MWh']:.0f} MWh/km²/yr "
              f"(conventional farm: {conv['annual_energy_MWh_per_km2']:.0f} MWh/km²/yr)")
    print(f"files in {args.out}/ (the folders of `awefarm powercurve`: case_E/, case_B/)")


if __name__ == "__main__":
    main()
