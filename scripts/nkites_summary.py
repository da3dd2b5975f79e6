#!/usr/bin/env python3
"""Tables and figure of the N-kite study (docs/beyond.md) from solve folders.

Reads the solution.json of each given folder (written by `awefarm solve`, or a study's
runs/pNNNN) and prints one Markdown row per folder; with --svg it draws PD, P, R, theta_e, a and
the ellipse shares against N for every setting. Nothing is computed here that solution.json does
not hold: the script selects and formats.

  scripts/nkites_summary.py free:3=out/B3 free:4=out/B4 fixed:3=out/E3 --svg docs/figures/x.svg
"""
import argparse
import json
import re
import sys


def load(path):
    with open(path + "/solution.json") as f:
        return json.load(f)


def active(sol):
    """Active constraints with the kite/node labels dropped (docs/beyond.md)."""
    names = []
    for a in sol["checks"].get("active_constraints") or []:
        m = re.match(r"([a-z_]+?)(\d*)(\[\d\])?( lower| upper)?$", a)
        base = m.group(1) if m else a
        side = {" lower": " ↓", " upper": " ↑"}.get(m.group(4) if m else None, "")
        key = base
        if base.startswith("stress") and m and m.group(2) == "10":
            key = "stress (main)"
        elif base.startswith("stress"):
            key = "stress (kite tethers)"
        item = (key, side)
        if item not in names:
            names.append(item)
    merged = {}
    for k, s in names:
        merged.setdefault(k, set()).add(s)
    out = []
    for k, sides in merged.items():
        s = "".join(x for x in (" ↓", " ↑") if x in sides).replace("  ", "")
        out.append(k + (s.replace(" ↓ ↑", " ↓↑") if s else ""))
    return ", ".join(out)


def envelope_max(sol, quantity, where_prefix=None, skip=None):
    vals = [e["max"] for e in sol.get("envelope", [])
            if e["quantity"] == quantity
            and (where_prefix is None or e["where"].startswith(where_prefix))
            and (skip is None or e["where"] != skip)]
    return max(vals) if vals else float("nan")


def row(setting, n, sol):
    s = sol["summary"]
    eu = sol.get("ellipse_use") or {}
    v = sol["checks"].get("verification") or {}
    main_f = envelope_max(sol, "tether_force", "tether 10")
    kite_f = envelope_max(sol, "tether_force", "tether", skip="tether 10")
    return {
        "setting": setting, "N": n,
        "PD": s["power_density_W_per_m2"], "P_kW": s["average_power_W"] / 1e3,
        "R": s["radius_m"], "theta_e": s["elevation_deg"], "a": s["induction_factor"],
        "ellipse": eu.get("swept_share", float("nan")),
        "twice": eu.get("swept_more_than_once_share", float("nan")),
        "F_main_kN": main_f / 1e3, "F_kite_kN": kite_f / 1e3,
        "V_max": s["max_airspeed_m_per_s"],
        "acc_max": envelope_max(sol, "node_acceleration"),
        "T": s["period_s"], "l_s": s["l_s_m"],
        "iterations": sol["total_iterations"],
        "idas": "passed" if v.get("passed") else ("FAILED" if v.get("ran") else "not run"),
        "idas_defect": v.get("max_state_defect", float("nan")),
        "warnings": len(sol.get("warnings") or []),
        "active": active(sol),
    }


def markdown(rows):
    head = ("| N | PD [MW/km²] | P̄ [kW] | R [m] | θe [°] | a | ellipse | twice | "
            "F main / kite [kN] | V_max [m/s] | node acc. [m/s²] | T [s] | l_s [m] | "
            "iterations | IDAS | warnings | active constraints |")
    lines = [head, "|" + "---|" * 17]
    for r in rows:
        lines.append(
            f"| {r['N']} | {r['PD']:.2f} | {r['P_kW']:.2f} | {r['R']:.1f} | {r['theta_e']:.1f} | "
            f"{r['a']:.3f} | {100 * r['ellipse']:.0f} % | {100 * r['twice']:.0f} % | "
            f"{r['F_main_kN']:.1f} / {r['F_kite_kN']:.1f} | {r['V_max']:.0f} | {r['acc_max']:.0f} | "
            f"{r['T']:.2f} | {r['l_s']:.1f} | {r['iterations']} | {r['idas']} "
            f"({r['idas_defect']:.0e}) | {r['warnings']} | {r['active']} |")
    return "\n".join(lines)


def svg(rows, path, refs=()):
    """Six panels (PD, P, R, theta_e, a, ellipse shares) against N, one line per setting;
    refs: (label, PD) reference lines on the PD panel."""
    panels = [("PD", "PD [MW/km²]"), ("P_kW", "P̄ [kW]"), ("R", "R [m]"),
              ("theta_e", "θe [°]"), ("a", "a [-]"), ("ellipse", "ellipse share (dashed: swept twice)")]
    settings = list(dict.fromkeys(r["setting"] for r in rows))
    colours = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd"]
    W, H, cols = 300, 210, 3
    ml, mr, mt, mb = 48, 10, 24, 30
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W * cols}" '
           f'height="{H * 2 + 24}" font-family="sans-serif" font-size="11">',
           f'<rect width="100%" height="100%" fill="white"/>']
    for p, (key, label) in enumerate(panels):
        ox, oy = (p % cols) * W, (p // cols) * H
        vals = [r[key] for r in rows] + ([r["twice"] for r in rows] if key == "ellipse" else [])
        if key == "PD":
            vals += [v for _, v in refs]
        lo, hi = 0.0, max(vals) * 1.1 if vals else 1.0
        if key == "theta_e":
            lo, hi = min(vals) - 3, max(vals) + 3
        x = lambda n: ox + ml + (n - 1) / 5 * (W - ml - mr)
        y = lambda v: oy + H - mb - (v - lo) / (hi - lo) * (H - mt - mb)
        out.append(f'<text x="{ox + ml}" y="{oy + 14}" font-weight="bold">{label}</text>')
        out.append(f'<rect x="{ox + ml}" y="{oy + mt}" width="{W - ml - mr}" '
                   f'height="{H - mt - mb}" fill="none" stroke="#888"/>')
        for n in range(1, 7):
            out.append(f'<text x="{x(n)}" y="{oy + H - mb + 14}" text-anchor="middle">{n}</text>')
        out.append(f'<text x="{ox + (W + ml) / 2}" y="{oy + H - 4}" text-anchor="middle">N</text>')
        for t in range(5):
            v = lo + (hi - lo) * t / 4
            out.append(f'<text x="{ox + ml - 4}" y="{y(v) + 4}" text-anchor="end">{v:.3g}</text>')
        for label_r, v in refs if key == "PD" else ():
            out.append(f'<line x1="{ox + ml}" x2="{ox + W - mr}" y1="{y(v):.1f}" y2="{y(v):.1f}" '
                       f'stroke="#777" stroke-dasharray="2 3"/>')
            out.append(f'<text x="{ox + W - mr - 4}" y="{y(v) - 3:.1f}" text-anchor="end" '
                       f'fill="#555">{label_r}</text>')
        for c, st in enumerate(settings):
            pts = sorted((r["N"], r[key], r["twice"]) for r in rows if r["setting"] == st)
            for idx, dash in ((1, ""), (2, ' stroke-dasharray="4 3"')) if key == "ellipse" else ((1, ""),):
                line = " ".join(f"{x(n):.1f},{y(q[idx - 1]):.1f}" for n, *q in pts)
                out.append(f'<polyline points="{line}" fill="none" stroke="{colours[c]}" '
                           f'stroke-width="1.5"{dash}/>')
                for n, *q in pts:
                    out.append(f'<circle cx="{x(n):.1f}" cy="{y(q[idx - 1]):.1f}" r="2.5" '
                               f'fill="{colours[c]}"/>')
    for c, st in enumerate(settings):
        out.append(f'<text x="{10 + 260 * c}" y="{H * 2 + 16}" fill="{colours[c]}">'
                   f'● {st}</text>')
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", help="SETTING:N=FOLDER")
    ap.add_argument("--svg", help="write the figure here")
    ap.add_argument("--json", help="write the rows here")
    ap.add_argument("--ref", action="append", default=[],
                    help="LABEL=PD: a reference line on the PD panel (e.g. 'paper E=5.9')")
    a = ap.parse_args()
    rows = []
    for spec in a.runs:
        key, folder = spec.rsplit("=", 1)
        setting, n = key.rsplit(":", 1)
        try:
            sol = load(folder)
        except OSError as e:
            print(f"{spec}: {e}", file=sys.stderr)
            continue
        if not sol.get("succeeded"):
            print(f"{spec}: not converged", file=sys.stderr)
            continue
        rows.append(row(setting, int(n), sol))
    for st in dict.fromkeys(r["setting"] for r in rows):
        print(f"\n{st}\n")
        print(markdown([r for r in rows if r["setting"] == st]))
    if a.svg:
        svg(rows, a.svg, [(r.rsplit('=', 1)[0], float(r.rsplit('=', 1)[1])) for r in a.ref])
    if a.json:
        with open(a.json, "w") as f:
            json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
