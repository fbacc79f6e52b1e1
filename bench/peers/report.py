"""Collect the peer runs of run.sh into one table (stdout) and one JSON file.

particle-steps/s = moving particles x steps / loop wall seconds, each code's own loop timer:
hugoniot's summary.json `wall_seconds` (the time loop), PySPH's "Run took" (Application.solve:
the integration loop, after code generation and compilation in setup), LAMMPS' "Loop time".
pair interactions/s = particle-steps/s x mean neighbours.
With --repeat N, every run was made N times (repetition k > 1 with the suffix _rk): each row is
the fastest of them, with all N wall times in `repeat_wall_seconds`.
"""
import argparse
import json
import os
import re
import sys

import numpy


def suffix(k):
    return "" if k == 1 else f"_r{k}"


def fastest(read, repeat):
    """The fastest of read(suffix) over the repetitions that gave a result, carrying every
    repetition's wall seconds; None when none did."""
    got = [r for r in (read(suffix(k)) for k in range(1, repeat + 1)) if r is not None]
    if not got:
        return None
    best = dict(min(got, key=lambda r: r["wall_seconds"]))
    best["repeat_wall_seconds"] = [r["wall_seconds"] for r in got]
    return best


def ours(work, case, n, sfx=""):
    path = os.path.join(work, f"ours_{case}_{n}{sfx}", "summary.json")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        s = json.load(f)
    return {
        "code": "hugoniot",
        "particles": s["particles"],
        "steps": s["steps"],
        "wall_seconds": s["wall_seconds"],
        "particle_steps_per_second": s["particle_steps_per_second"],
        "mean_neighbours": s["mean_neighbours"],
        "pair_interactions_per_second": s["pair_interactions_per_second"],
        "timer": "summary.json wall_seconds (time loop)",
    }


def pysph_neighbours(work):
    """Mean bar-bar neighbours (self included) within PySPH's support 2 h = 2 hdx dx at t = 0."""
    sys.path.insert(0, os.path.join(work, "pysph"))
    import taylor_bar_s18 as tb  # noqa: E402  (the patched copy; importing does not run it)

    support = 2.0 * tb.hdx * tb.dx
    xarr = numpy.arange(-tb.bar_width / 2.0, tb.bar_width / 2.0 + tb.dx, tb.dx)
    yarr = numpy.arange(4 * tb.dx, 0.0254 + 4 * tb.dx, tb.dx)
    x, y = numpy.meshgrid(xarr, yarr)
    p = numpy.c_[x.ravel(), y.ravel()]
    d2 = ((p[:, None, :] - p[None, :, :]) ** 2).sum(-1)
    return float((d2 < support * support).sum(1).mean())


def pysph(work, n, steps, nb, sfx=""):
    path = os.path.join(work, "pysph", f"pysph_{n}{sfx}.log")
    if not os.path.exists(path):
        return None
    text = open(path).read()
    took = re.findall(r"Run took: ([0-9.eE+-]+) secs", text)
    bar = re.search(r"^\s*bar: (\d+)", text, re.M)
    total = re.search(r"^\s*Total: (\d+)", text, re.M)
    if not took or not bar:
        return None
    wall = float(took[-1])
    moving = int(bar.group(1))
    pss = moving * steps / wall
    return {
        "code": "PySPH 1.0b2" + (" (OpenMP)" if n > 1 else ""),
        "particles": moving,
        "particles_with_plate": int(total.group(1)) if total else None,
        "steps": steps,
        "wall_seconds": wall,
        "particle_steps_per_second": pss,
        "mean_neighbours": nb,
        "pair_interactions_per_second": pss * nb,
        "timer": "PySPH 'Run took' (Application.solve, after setup/compilation)",
    }


def lammps(work, n, sfx=""):
    path = os.path.join(work, "lammps", f"log_{n}{sfx}.lammps")
    if not os.path.exists(path):
        return None
    text = open(path).read()
    m = re.findall(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", text)
    nb = re.findall(r"MEAN_NEIGHBOURS ([0-9.eE+-]+)", text)
    if not m:
        return None
    wall, procs, steps, atoms = m[-1]
    wall, steps, atoms = float(wall), int(steps), int(atoms)
    pss = atoms * steps / wall
    nbv = float(nb[-1]) if nb else None
    return {
        "code": "LAMMPS smd/tlsph" + (f" (MPI x{procs})" if int(procs) > 1 else ""),
        "particles": atoms,
        "steps": steps,
        "wall_seconds": wall,
        "particle_steps_per_second": pss,
        "mean_neighbours": nbv,
        "pair_interactions_per_second": pss * nbv if nbv else None,
        "timer": "LAMMPS 'Loop time' (run, after setup)",
    }


def cpu_model():
    """The CPU as /proc/cpuinfo names it, with the x86 family and model (they tell AMD's
    generations apart: family 25 model 1 is Zen 3, family 26 Zen 5), or 'unknown'."""
    try:
        fields = {}
        with open("/proc/cpuinfo") as f:
            for line in f:
                if ":" in line:
                    k, v = line.split(":", 1)
                    fields.setdefault(k.strip(), v.strip())
        name = fields.get("model name", "unknown")
        if "cpu family" in fields and "model" in fields:
            name += f" (family {fields['cpu family']}, model {fields['model']})"
        return name
    except OSError:
        return "unknown"


def read_clocks(work):
    """clock.txt of run.sh: one line per timed run, its tag and the probe of every core."""
    path = os.path.join(work, "clock.txt")
    out = []
    if os.path.exists(path):
        for line in open(path).read().splitlines():
            parts = line.split()
            if parts:
                try:
                    out.append((parts[0], [float(x) for x in parts[1:]]))
                except ValueError:
                    pass
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--work", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--cores", required=True)
    ap.add_argument("--steps-2d", type=int, required=True)
    ap.add_argument("--dt-2d", type=float, required=True)
    ap.add_argument("--bench-json")
    ap.add_argument("--repeat", type=int, default=1)
    a = ap.parse_args()
    cores = [int(c) for c in a.cores.split()]
    status = open(os.path.join(a.work, "status.txt")).read().splitlines()

    nb2d = pysph_neighbours(a.work)
    rows = []
    ratios = []
    for case, peer_of in (("taylor_bar_2d", lambda n, x: pysph(a.work, n, a.steps_2d, nb2d, x)),
                          ("taylor_bar_3d", lambda n, x: lammps(a.work, n, x))):
        for n in cores:
            o = fastest(lambda x: ours(a.work, case[-2:], n, x), a.repeat)
            if o is None:
                sys.exit(f"report.py: no summary.json of our {case} on {n} core(s) in {a.work}")
            p = fastest(lambda x: peer_of(n, x), a.repeat)
            o.update(case=case, cores=n)
            rows.append(o)
            r = {"case": case, "cores": n}
            if p is None:
                why = [s for s in status if s.split(":")[0].split()[1:] == [str(n)]
                       and s.startswith(("pysph" if case.endswith("2d") else "lammps"))]
                r["peer"] = None
                r["why"] = "; ".join(why) or "peer output not found"
            else:
                p.update(case=case, cores=n)
                rows.append(p)
                r["peer"] = p["code"]
                r["particle_steps_ratio"] = o["particle_steps_per_second"] / p["particle_steps_per_second"]
                if p["pair_interactions_per_second"]:
                    r["pair_interactions_ratio"] = (o["pair_interactions_per_second"]
                                                    / p["pair_interactions_per_second"])
            ratios.append(r)

    hdr = f"{'case':<14} {'code':<26} {'cores':>5} {'particles':>9} {'steps':>6} {'wall s':>8} " \
          f"{'particle-steps/s':>16} {'pairs/s':>10} {'neighbours':>10}"
    print()
    print(hdr)
    print("-" * len(hdr))
    for x in rows:
        pis = x["pair_interactions_per_second"]
        nb = x["mean_neighbours"]
        print(f"{x['case']:<14} {x['code']:<26} {x['cores']:>5} {x['particles']:>9} {x['steps']:>6} "
              f"{x['wall_seconds']:>8.2f} {x['particle_steps_per_second']:>16.3e} "
              f"{(f'{pis:.3e}' if pis else '-'):>10} {(f'{nb:.1f}' if nb else '-'):>10}"
              + (f"  fastest of {len(x['repeat_wall_seconds'])} ({min(x['repeat_wall_seconds']):.2f}-"
                 f"{max(x['repeat_wall_seconds']):.2f} s)" if len(x["repeat_wall_seconds"]) > 1 else ""))
    print()
    print(f"{'case':<14} {'cores':>5} {'peer':<26} {'ours/peer particle-steps/s':>27} {'ours/peer pairs/s':>18}")
    for r in ratios:
        if r["peer"] is None:
            print(f"{r['case']:<14} {r['cores']:>5} {'(not measured)':<26} {r['why']}")
        else:
            pr = r.get("pair_interactions_ratio")
            print(f"{r['case']:<14} {r['cores']:>5} {r['peer']:<26} {r['particle_steps_ratio']:>27.2f} "
                  f"{(f'{pr:.2f}' if pr else '-'):>18}")
    clocks = read_clocks(a.work)
    if clocks:
        print()
        print("Clock probe just before each timed run (GHz, the slowest core; `hugoniot bench --clock-only`):")
        for code in ("hugoniot", "pysph", "lammps"):
            g = [min(v) for tag, v in clocks if tag.startswith(code) and v]
            if g:
                print(f"  {code:<9} {min(g):.2f}-{max(g):.2f} over {len(g)} runs")
    print()
    print("PySPH particles: the 1407 bar particles it integrates (its 80 plate particles are sources only).")
    print(f"Machine: {cpu_model()}, {os.cpu_count()} cores. It may be shared: the figures are as noisy as")
    print("its load, and they compare only with figures from the same machine.")

    bench = None
    if a.bench_json and os.path.exists(a.bench_json):
        with open(a.bench_json) as f:
            bench = json.load(f)
    doc = {
        "note": "particle-steps/s over each code's own time-loop timer; see bench/peers/README.md",
        "work_directory": a.work,
        "cpu_count": os.cpu_count(),
        "cpu": cpu_model(),
        "load_average": os.getloadavg(),
        "repeat": a.repeat,
        "clock_probe_ghz": [{"run": tag, "ghz": v} for tag, v in clocks],
        "runs": rows,
        "ratios": ratios,
        "not_measured": status,
        "hugoniot_bench": bench,
    }
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    with open(a.out, "w") as f:
        json.dump(doc, f, indent=2)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
