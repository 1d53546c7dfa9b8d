#!/usr/bin/env python3
"""Turns the raw results of bench/run_benchmarks.sh into Markdown (standard library only).

    python3 bench/make_report.py --results BUILD_DIR/bench-results [--output docs/benchmarks.md]

Reads RESULTS/runs.csv (one line per `cairn optimize` process), the --stats-json files it names,
RESULTS/incremental_*.md and raw/incremental_*.csv (the replay benchmark), raw/micro.json (Google
Benchmark), ceres_report_*.txt (`cairn optimize -v`), raw/odometry.jsonl and
raw/registration.jsonl (the frontend's benchmarks on real frames), raw/loops.jsonl and
raw/faces.jsonl (the loop closure). Writes RESULTS/results.md (the tables),
RESULTS/summary.csv (one line per file and objective) and, with --output, the whole report with
the machine described.
"""

import argparse
import csv
import datetime
import json
import math
import os
import platform
import re
import statistics
import subprocess
import sys

# Whole-process times quoted in the issue (GTSAM 4 LM from chordal; g2o at its fastest setting
# that reaches the minimum), seconds, "a machine of this kind". Not measured here: neither GTSAM
# nor g2o is packaged in Debian 12.
REFERENCE_TIMES = {
    "3d_sphere2500": (0.62, 0.74, "g2o: Gauss-Newton, spanning-tree guess"),
    "3d_torus3D": (1.74, 1.66, "g2o without the guess: local minimum, chi2 23009 vs 14575"),
    "3d_parking-garage": (0.48, 0.22, "GTSAM Gauss-Newton from the file: 0.19 s"),
    "3d_cubicle": (1.54, 8.6, "GTSAM with the cross blocks dropped; several g2o settings diverge"),
    "2d_input_M3500_g2o": (0.22, 0.12, ""),
    "2d_intel": (0.07, 0.07, "GTSAM from the file (its 2D chordal initialisation failed)"),
}
TABLE_ORDER = list(REFERENCE_TIMES)

# shared/datasets/posegraph/REFERENCE.md: §3.3 measured minima of g2o's chi2 (chordal start, local,
# uncertified) and §3.1 SE-Sync's certified f* (reproduced to the printed digits). In 2D Cairn's
# default objective equals g2o's chi2, so the chi2 minima apply to the default objective too.
CHI2_MIN = {
    "3d_sphere2500": 727.1497,
    "3d_torus3D": 14574.75,
    "3d_parking-garage": 1.238691,
    "3d_smallGrid3D": 458.1538,
    "3d_tinyGrid3D": 6.727882,
    "2d_input_M3500_g2o": 137.9130,
    "2d_intel": 45.00470,
    "2d_input_INTEL_g2o": 215.8302,
    "2d_input_MITb_g2o": 41.16327,
    "2d_CSAIL": 40.55513,
    "2d_manhattan": 3549.037,
}
SESYNC_FSTAR = {
    "2d_manhattan": 6431.391,
    "2d_CSAIL": 31.70372,
    "2d_intel": 52.34823,
    "3d_sphere2500": 1687.006,
    "3d_torus3D": 24227.05,
    "3d_parking-garage": 1.262524,
    "3d_cubicle": 717.1260,
    "3d_smallGrid3D": 1025.398,
    "3d_tinyGrid3D": 18.51937,
}
REL_TOL = 1e-4  # the reference values carry 7 significant digits


def run(cmd):
    try:
        return subprocess.run(cmd, capture_output=True, text=True, check=False).stdout.strip()
    except OSError:
        return ""


def machine(repo):
    info = {}
    lscpu = run(["lscpu"])
    for line in lscpu.splitlines():
        key, _, value = line.partition(":")
        info["lscpu " + key.strip()] = value.strip()
    mem_kb = 0
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemTotal:"):
                    mem_kb = int(line.split()[1])
    except OSError:
        pass
    os_name = platform.system()
    try:
        with open("/etc/os-release") as f:
            for line in f:
                if line.startswith("PRETTY_NAME="):
                    os_name = line.split("=", 1)[1].strip().strip('"')
    except OSError:
        pass
    packages = {}
    for pkg in ["libceres-dev", "libsuitesparse-dev", "libeigen3-dev", "libbenchmark-dev"]:
        packages[pkg] = run(["dpkg-query", "-W", "-f=${Version}", pkg]) or "not installed"
    gxx = run(["g++", "--version"]).splitlines()
    blas = ""
    for line in run(["update-alternatives", "--query", "libblas.so.3-x86_64-linux-gnu"]).splitlines():
        if line.startswith("Value:"):
            blas = line.split(":", 1)[1].strip()
    commit = run(["git", "-C", repo, "rev-parse", "--short", "HEAD"])
    dirty = run(["git", "-C", repo, "status", "--porcelain", "--untracked-files=no"])
    return {
        "cpu": info.get("lscpu Model name", platform.processor() or "unknown"),
        "cpus": info.get("lscpu CPU(s)", str(os.cpu_count())),
        "threads_per_core": info.get("lscpu Thread(s) per core", "?"),
        "mhz": info.get("lscpu CPU max MHz") or info.get("lscpu CPU MHz", ""),
        "ram_gib": mem_kb / 1024 / 1024,
        "os": os_name,
        "kernel": platform.release(),
        "gxx": gxx[0] if gxx else "unknown",
        "packages": packages,
        "blas": blas or "unknown",
        "commit": commit + (" (working tree with uncommitted changes)" if dirty else ""),
    }


def fnum(x, digits=7):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "-"
    return f"{x:.{digits}g}"


def fsec(x):
    if x is None:
        return "-"
    return f"{x:.3f}" if x < 10 else f"{x:.1f}"


def check(value, reference):
    """'= ref', 'lower' or 'HIGHER' against a reference minimum."""
    if value is None or reference is None:
        return "-"
    if abs(value - reference) <= REL_TOL * abs(reference):
        return "= ref"
    return "lower" if value < reference else "**HIGHER**"


def load_runs(results):
    groups = {}
    with open(os.path.join(results, "runs.csv")) as f:
        for row in csv.DictReader(f):
            key = (row["suite"], row["name"], row["objective"])
            g = groups.setdefault(key, {"suite": row["suite"], "name": row["name"],
                                        "objective_kind": row["objective"], "file": row["file"],
                                        "runs": []})
            stats = None
            if row["exit_code"] == "0" and os.path.exists(row["json"]):
                with open(row["json"]) as jf:
                    stats = json.load(jf)
            g["runs"].append({
                "wall": float(row["wall_seconds"]),
                "rss_kb": int(row["peak_rss_kb"]) if row["peak_rss_kb"] else None,
                "exit": int(row["exit_code"]),
                "stats": stats,
            })
    out = []
    for g in groups.values():
        ok = [r for r in g["runs"] if r["exit"] == 0 and r["stats"]]
        walls = [r["wall"] for r in ok]
        rss = [r["rss_kb"] for r in ok if r["rss_kb"] is not None]
        objectives = [r["stats"]["objective"] for r in ok]
        s0 = ok[0]["stats"] if ok else {}

        def med(field):
            values = [r["stats"][field] for r in ok]
            return statistics.median(values) if values else None

        spread = (max(objectives) - min(objectives)) / max(abs(min(objectives)), 1e-300) \
            if objectives else 0.0
        g.update({
            "n": len(g["runs"]),
            "failures": len(g["runs"]) - len(ok),
            "median": statistics.median(walls) if walls else None,
            "min": min(walls) if walls else None,
            "max": max(walls) if walls else None,
            "rss_mb": max(rss) / 1024 if rss else None,
            "objective": statistics.median(objectives) if objectives else None,
            "objective_spread": spread,
            "iterations": s0.get("iterations"),
            "read": med("read_seconds"),
            "init": med("init_seconds"),
            "solve": med("solve_seconds"),
            "poses": s0.get("poses"),
            "edges": s0.get("edges"),
            "dimension": s0.get("dimension"),
            "termination": ",".join(sorted({r["stats"]["termination"] for r in ok})) or "-",
            "usable": all(r["stats"].get("usable", False) for r in ok) if ok else False,
            "repaired": s0.get("information_repaired", 0),
            "initial_objective": s0.get("initial_objective"),
        })
        out.append(g)
    return out


def find(groups, suite, name, objective):
    for g in groups:
        if g["suite"] == suite and g["name"] == name and g["objective_kind"] == objective:
            return g
    return None


def display(name):
    return name.replace("_", "/", 1)


def time_cell(g):
    if g is None or g["median"] is None:
        return "-"
    if g["n"] == 1:
        return fsec(g["median"])
    return f"{fsec(g['median'])} ({fsec(g['min'])}-{fsec(g['max'])})"


def note(g):
    parts = []
    if g["failures"]:
        parts.append(f"**{g['failures']} of {g['n']} runs failed**")
    if g["termination"] not in ("convergence", "-"):
        parts.append(f"termination {g['termination']}")
    if not g["usable"] and not g["failures"]:
        parts.append("**not usable**")
    if g["objective_spread"] > 1e-9:
        parts.append(f"objective varies by {g['objective_spread']:.1e} across runs")
    if g["repaired"]:
        parts.append(f"{g['repaired']} indefinite information matrices repaired to PSD")
    return "; ".join(parts)


def percentile(values, p):
    if not values:
        return None
    v = sorted(values)
    rank = p / 100 * (len(v) - 1)
    lo = math.floor(rank)
    hi = min(lo + 1, len(v) - 1)
    return v[lo] * (1 - (rank - lo)) + v[hi] * (rank - lo)


def incremental_windows(path):
    """Odometry-update latency percentiles near 1000 and 5000 vertices, and full-update times."""
    rows = []
    with open(path) as f:
        for row in csv.DictReader(f):
            rows.append(row)
    if not rows:
        return []
    n = max(int(r["vertices"]) for r in rows)
    windows = []
    for centre in (1000, 2500, 5000):
        lo, hi = int(centre * 0.9), int(centre * 1.0)
        if n < lo:
            continue
        if centre == 2500 and n > 3000:
            continue
        odo = [float(r["seconds"]) for r in rows
               if r["mode"] == "local" and r["new_vertex"] == "1" and lo < int(r["vertices"]) <= hi]
        loop = [float(r["seconds"]) for r in rows
                if r["mode"] == "local" and r["new_vertex"] == "0" and lo < int(r["vertices"]) <= hi]
        full = [float(r["seconds"]) for r in rows
                if r["mode"] == "full" and lo < int(r["vertices"]) <= hi]
        windows.append({"window": f"{lo + 1}-{hi}", "odo": odo, "loop": loop, "full": full})
    return windows


def benchmark_ms(b):
    """A Google Benchmark entry's real time in milliseconds."""
    return b["real_time"] * {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b.get("time_unit", "ns")]


def ms(x):
    if x is None:
        return "-"
    x *= 1e3
    return f"{x:.2f}" if x < 10 else f"{x:.1f}"


def ceres_stages(path):
    """Time lines of a Ceres full report."""
    stages = {}
    with open(path) as f:
        text = f.read()
    for key in ["Preprocessor", "Residual only evaluation", "Jacobian & residual evaluation",
                "Linear solver", "Minimizer", "Total"]:
        m = re.search(r"^\s*" + re.escape(key) + r"\s+([0-9.eE+-]+)", text, re.M)
        if m:
            stages[key] = float(m.group(1))
    m = re.search(r"Minimizer iterations\s+(\d+)", text)
    if m:
        stages["iterations"] = int(m.group(1))
    m = re.search(r"init chordal ([0-9.eE+-]+) s", text)
    if m:
        stages["chordal"] = float(m.group(1))
    return stages


def tables(results, groups):
    md = []
    w = md.append

    # 1. The comparison table of the issue.
    w("### Against GTSAM and g2o (the issue's table)\n")
    w("Cairn: whole process (`cairn optimize FILE -q --stats-json ...`: start, read, chordal "
      "initialisation, solve, exit), median of the runs with (min-max). GTSAM/g2o: the issue's "
      "quoted figures, **not measured here**. Ratio = reference time / Cairn median time "
      "(the goal is >= 2).\n")
    w("| file | poses | edges | Cairn default [s] | objective | GTSAM 4 LM [s] | GTSAM/Cairn "
      "| Cairn `--objective g2o` [s] | chi2 | chi2 min (REFERENCE §3.3) | g2o [s] | g2o/Cairn |")
    w("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for name in TABLE_ORDER:
        d = find(groups, "files", name, "default")
        c = find(groups, "files", name, "g2o")
        if d is None and c is None:
            continue
        gt, g2, _ = REFERENCE_TIMES[name]
        ref_chi2 = CHI2_MIN.get(name)
        r1 = f"{gt / d['median']:.2f}" if d and d["median"] else "-"
        r2 = f"{g2 / c['median']:.2f}" if c and c["median"] else "-"
        chi2 = "-"
        if c and c["objective"] is not None:
            chi2 = fnum(c["objective"])
            if ref_chi2:
                chi2 += f" ({check(c['objective'], ref_chi2)})"
        w(f"| {display(name)} | {(d or c)['poses']} | {(d or c)['edges']} | {time_cell(d)} | "
          f"{fnum(d['objective']) if d else '-'} | {gt} | {r1} | {time_cell(c)} | {chi2} | "
          f"{fnum(ref_chi2) if ref_chi2 else 'n/a'} | {g2} | {r2} |")
    w("")
    w("Reference notes (from the issue): " + "; ".join(
        f"{display(k)}: {v[2]}" for k, v in REFERENCE_TIMES.items() if v[2]) + ".\n")

    # 2. Every shared file with the defaults.
    w("### Every shared benchmark file, default settings\n")
    w("Default objective (full-angle rotation residual, as GTSAM/SE-Sync read g2o's information), "
      "chordal initialisation, Levenberg-Marquardt. Times in seconds; read/init/solve are the "
      "medians of the in-process timers of `--stats-json`; peak RSS is from one more run under "
      "GNU time (whole process). In 2D the default objective equals g2o's chi2, so REFERENCE "
      "§3.3's chi2 minima are the check; for 3D files REFERENCE.md has no minimum of this "
      "objective.\n")
    w("| file | poses | edges | wall median (min-max) | read | init | solve | iterations "
      "| objective | reference min | check | peak RSS [MB] | notes |")
    w("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for g in sorted((g for g in groups if g["suite"] == "files" and g["objective_kind"] == "default"),
                    key=lambda g: g["name"]):
        ref = CHI2_MIN.get(g["name"]) if g["dimension"] == 2 else None
        w(f"| {display(g['name'])} | {g['poses']} | {g['edges']} | {time_cell(g)} | "
          f"{fsec(g['read'])} | {fsec(g['init'])} | {fsec(g['solve'])} | {g['iterations']} | "
          f"{fnum(g['objective'])} | {fnum(ref) if ref else '-'} | {check(g['objective'], ref)} | "
          f"{fnum(g['rss_mb'], 4)} | {note(g)} |")
    w("")

    # 3. g2o objective and SE-Sync objective.
    for kind, refs, title, refname in [
            ("g2o", CHI2_MIN, "`--objective g2o` (g2o's chi2, half-angle rotation residual)",
             "chi2 min (REFERENCE §3.3)"),
            ("se-sync", SESYNC_FSTAR, "`--objective se-sync` (SE-Sync's F)",
             "certified f* (REFERENCE §3.1)")]:
        rows = [g for g in groups if g["suite"] == "files" and g["objective_kind"] == kind]
        if not rows:
            continue
        w(f"### {title}\n")
        w(f"| file | wall median (min-max) | init | solve | iterations | objective | {refname} "
          "| relative gap | check | peak RSS [MB] | notes |")
        w("|---|---|---|---|---|---|---|---|---|---|---|")
        for g in sorted(rows, key=lambda g: g["name"]):
            ref = refs.get(g["name"])
            gap = (g["objective"] - ref) / ref if ref and g["objective"] is not None else None
            w(f"| {display(g['name'])} | {time_cell(g)} | {fsec(g['init'])} | {fsec(g['solve'])} | "
              f"{g['iterations']} | {fnum(g['objective'])} | {fnum(ref) if ref else 'n/a'} | "
              f"{f'{gap:.1e}' if gap is not None else '-'} | {check(g['objective'], ref)} | "
              f"{fnum(g['rss_mb'], 4)} | {note(g)} |")
        w("")

    # 4. Synthetic graphs.
    rows = [g for g in groups if g["suite"] == "synthetic"]
    if rows:
        w("### Synthetic graphs (`cairn graph-sim`, default noise 0.05 m / 0.01 rad, seed 1)\n")
        w("Time and peak memory against size; default settings. The 100k sphere is the median of "
          "at most 3 runs.\n")
        w("| graph | poses | edges | wall median (min-max) [s] | init | solve | iterations "
          "| objective | peak RSS [MB] | wall per pose [us] | RSS per pose [kB] | notes |")
        w("|---|---|---|---|---|---|---|---|---|---|---|---|")

        def size_key(g):
            kind, _, n = g["name"].rpartition("_")
            return (kind != "sphere", kind, int(n))

        for g in sorted(rows, key=size_key):
            per_pose = g["median"] / g["poses"] * 1e6 if g["median"] and g["poses"] else None
            rss_pose = g["rss_mb"] * 1024 / g["poses"] if g["rss_mb"] and g["poses"] else None
            w(f"| {g['name'].replace('_', ' ')} | {g['poses']} | {g['edges']} | {time_cell(g)} | "
              f"{fsec(g['init'])} | {fsec(g['solve'])} | {g['iterations']} | {fnum(g['objective'])} | "
              f"{fnum(g['rss_mb'], 4)} | {fnum(per_pose, 3)} | {fnum(rss_pose, 3)} | {note(g)} |")
        w("")

    # 5. Incremental replay.
    inc = sorted(f for f in os.listdir(results) if f.startswith("incremental_") and f.endswith(".md"))
    if inc:
        w("### Incremental replay (`cairn_incremental_replay_bench`)\n")
        w("Each graph is replayed constraint by constraint (sorted by max(from, to)) into "
          "`IncrementalOptimizer3`/`2` with the default `IncrementalOptions` (3 hops, at most 64 "
          "free poses, 10 iterations); a new vertex starts at the prediction from its other end. "
          "A `kLocal` update follows every constraint; `kFull` updates run every 100 vertices "
          "(\"every100\") or after every vertex that received a loop constraint (\"onloop\"). "
          "Latency = wall time of AddVertex/AddConstraint + Update. Target (DDS service issue): "
          "p99 of odometry updates below 33 ms with 1,000 and 5,000 keyframes.\n")
        w("Summary near 1,000 / 2,500 / 5,000 vertices (the 10% of the replay just below each size):\n")
        w("| replay | vertices | odometry updates | p50 [ms] | p90 | p99 | max | loop-update p99 "
          "| full updates: median [ms] | max |")
        w("|---|---|---|---|---|---|---|---|---|---|")
        for f in inc:
            label = f[len("incremental_"):-3]
            path = os.path.join(results, "raw", f"incremental_{label}.csv")
            if not os.path.exists(path):
                continue
            for win in incremental_windows(path):
                odo = win["odo"]
                w(f"| {label} | {win['window']} | {len(odo)} | {ms(percentile(odo, 50))} | "
                  f"{ms(percentile(odo, 90))} | {ms(percentile(odo, 99))} | "
                  f"{ms(percentile(odo, 100))} | {ms(percentile(win['loop'], 99))} | "
                  f"{ms(percentile(win['full'], 50))} | {ms(percentile(win['full'], 100))} |")
        w("")
        for f in inc:
            with open(os.path.join(results, f)) as fh:
                text = fh.read().strip()
            w(text.replace("### Incremental replay:", "#### Replay:") + "\n")
            tpath = os.path.join(results, "raw", f[:-3] + ".time")
            if os.path.exists(tpath):
                with open(tpath) as th:
                    last = th.read().strip().splitlines()
                if last and last[-1].isdigit():
                    w(f"Peak RSS of the replay process: {int(last[-1]) / 1024:.0f} MB.\n")

    # 6. Micro-benchmarks.
    micro = os.path.join(results, "raw", "micro.json")
    if os.path.exists(micro):
        with open(micro) as f:
            data = json.load(f)
        w("### Micro-benchmarks (`cairn_optimizer_micro_bench`, Google Benchmark)\n")
        w("Argument 0 = sphere2500 from the shared data, otherwise a synthetic sphere of that many "
          "poses. Real time per iteration.\n")
        w("| benchmark | graph | real time [ms] | CPU time [ms] | iterations | counters |")
        w("|---|---|---|---|---|---|")
        for b in data.get("benchmarks", []):
            if b.get("error_occurred"):
                w(f"| {b['name']} | - | skipped: {b.get('error_message', '')} | | | |")
                continue
            unit = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b.get("time_unit", "ns")]
            counters = ", ".join(f"{k} {fnum(b[k], 7)}" for k in ("objective", "lm_iterations")
                                 if k in b)
            w(f"| {b['name']} | {b.get('label', '')} | {b['real_time'] * unit:.3f} | "
              f"{b['cpu_time'] * unit:.3f} | {b['iterations']} | {counters} |")
        w("")

    # 7. Frontend frame rates.
    frontend = os.path.join(results, "raw", "frontend.json")
    if os.path.exists(frontend):
        with open(frontend) as f:
            data = json.load(f)
        w("### Frontend frame rates (`cairn_frontend_bench`, Google Benchmark, one thread)\n")
        w("The synthetic generator (render, sensor model) and the fringe decoder at 640x480 on the "
          "default rubble scene along the traverse. Real time per frame.\n")
        w("| benchmark | what | time per frame [ms] | frames per second |")
        w("|---|---|---|---|")
        for b in data.get("benchmarks", []):
            per_frame_ms = benchmark_ms(b)
            w(f"| {b['name']} | {b.get('label', '')} | {per_frame_ms:.1f} | "
              f"{1000.0 / per_frame_ms:.1f} |")
        w("")

    # 8. Visual odometry: real frames against OpenCV, synthetic drift and recall.
    odometry = os.path.join(results, "raw", "odometry.jsonl")
    if os.path.exists(odometry):
        rows = [json.loads(line) for line in open(odometry) if line.strip().startswith("{")]
        real = [r for r in rows if "method" in r]
        synthetic = [r for r in rows if "synthetic" in r]
        if real:
            w("### Visual odometry on real frames (`cairn_odometry_bench`, shared TUM frames)\n")
            w("Per-frame trajectory, ATE RMSE and RPE over 1 s with the TUM rules; each method on the "
              "same frames in the same run (median time of the repeats). `cairn sift` / `cairn orb`: "
              "the covisibility graph in the local mapper (`cairn odometry`'s default), the "
              "trajectory on the final keyframes; `chain`: each keyframe registered to its "
              "predecessor only (`--chain`). OpenCV's methods run frame to frame with the same "
              "camera matrix. Target: lower ATE and RPE than every OpenCV method on every "
              "sequence.\n")
            w("| sequence | method | frames | ATE RMSE [mm] | RPE 1 s [mm] | RPE 1 s [deg] | "
              "time per frame [ms] |")
            w("|---|---|---|---|---|---|---|")
            for r in real:
                w(f"| {r.get('sequence', '')} | {r['method']} | {r['frames']} | "
                  f"{1000 * r['ate_rmse_m']:.2f} | "
                  f"{1000 * r.get('rpe_1s_translation_rmse_m', float('nan')):.1f} | "
                  f"{r.get('rpe_1s_rotation_rmse_deg', float('nan')):.2f} | "
                  f"{r['ms_per_frame_median']:.1f} |")
            w("")
            staged = [r for r in real if "stages_ms_per_frame" in r]
            if staged:
                stages = ["depth_time", "detect_intensity", "detect_depth", "cluster", "match", "ransac", "icp",
                          "reprojection", "covisibility", "total"]
                w("Cairn's stage times on the real frames (ms per frame, mean over the frames of "
                  "the median run; `covisibility` is the new keyframes' registrations to their "
                  "window, `total` the frontend's wall time without the optimiser):\n")
                w("| sequence | method | " + " | ".join(stages) + " |")
                w("|---|---|" + "---|" * len(stages))
                for r in staged:
                    t = r["stages_ms_per_frame"]
                    w(f"| {r.get('sequence', '')} | {r['method']} | " +
                      " | ".join(f"{t.get(k, float('nan')):.1f}" for k in stages) + " |")
                w("")
        if synthetic:
            w("### Visual odometry on synthetic sequences (drift without loop closure, recall)\n")
            w("Default rubble scene, 640x480, SIFT mode. Error = position error of the last frame (and the "
              "largest over the run) relative to the first frame, against the distance travelled; target "
              "<= 1 % (seed 000: 4.8 % over 941 cm). Recall as seed 000 defines it, against the keyframe "
              "(target >= 85 % for clusters; the seed measured 42 % for single keypoints); in brackets the "
              "recall of the appearance-only matching, before the guided second pass.\n")
            w("| trajectory | sensor | frames | path [m] | final error [mm] | final [%] | max [%] | "
              "keyframes | fallbacks | clusters/frame | cluster recall (appearance only) | keypoint recall | "
              "odometry [ms/frame] |")
            w("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
            for r in synthetic:
                w(f"| {r['synthetic']} | {r['sensor']} | {r['frames']} | {r['path_m']:.2f} | "
                  f"{1000 * r['final_error_m']:.1f} | {r['final_error_percent']:.2f} | "
                  f"{r['max_error_percent']:.2f} | {r['keyframes']} | {r['fallbacks']} | "
                  f"{r['clusters_per_frame']:.1f} | {100 * r['cluster_recall']:.0f} % "
                  f"({100 * r.get('appearance_cluster_recall', r['cluster_recall']):.0f} %) | "
                  f"{100 * r['keypoint_recall']:.0f} % | {r['odometry_ms_per_frame']:.0f} |")
            w("")

    # 9. Registration accuracy by baseline on the real frames.
    registration = os.path.join(results, "raw", "registration.jsonl")
    if os.path.exists(registration):
        rows = [json.loads(line) for line in open(registration) if line.strip().startswith("{")]
        if rows:
            order = {"0-5 deg": 0, "5-10 deg": 1, "10-20 deg": 2, ">20 deg": 3}
            rows.sort(key=lambda r: (r["sequence"], r["mode"], r["variant"],
                                     order.get(r["true_rotation"], 9)))
            w("### Registration accuracy by baseline on real frames (`cairn_registration_bench`)\n")
            w("Every 10th frame a reference, each of the next 15 frames registered to it (the "
              "odometry with the reference kept as its keyframe, no covisibility window), until one "
              "fails; the error of each registration against the ground truth's relative pose, "
              "binned by the true rotation between the two views. `full` is the default "
              "(RANSAC, ICP, reprojection refinement); `no-icp`, `no-reprojection` and `ransac` "
              "leave steps out. These are the constraints the keyframe graph is built from, "
              "measured apart from the choice of keyframes.\n")
            w("| sequence | mode | variant | true rotation | registrations | failed | "
              "translation median / p90 [mm] | rotation median / p90 [deg] |")
            w("|---|---|---|---|---|---|---|---|")
            def cell(r, key, digits):  # null when every registration of the bin failed
                return "-" if r.get(key) is None else f"{r[key]:.{digits}f}"
            for r in rows:
                w(f"| {r['sequence']} | {r['mode']} | {r['variant']} | {r['true_rotation']} | "
                  f"{r['registrations']} | {r['failed']} | "
                  f"{cell(r, 'translation_mm_median', 1)} / {cell(r, 'translation_mm_p90', 1)} | "
                  f"{cell(r, 'rotation_deg_median', 2)} / {cell(r, 'rotation_deg_p90', 2)} |")
            w("")
    # 10. Loop closure.
    loops = os.path.join(results, "raw", "loops.jsonl")
    if os.path.exists(loops):
        rows = [json.loads(line) for line in open(loops) if line.strip().startswith("{")]
        if rows:
            w("### Loop closure (`cairn loops eval`, faces against the bag-of-words baseline)\n")
            w("The frontend's keyframes (SIFT) of each sequence through the loop detector: `faces` "
              "(landmark faces, seed 003: signature search, configuration reasoning), `bow` "
              "(OpenCV's BOWKMeansTrainer vocabulary of 500 words, tf-idf, cosine; trained on a "
              "second synthetic room for the synthetic loops and on the other real sequence for "
              "the real ones), `both` (their candidates together); the same verification "
              "(RANSAC, ICP) for all. A true loop: 30 % depth overlap by the true poses and 1.5 m "
              "of path apart. Loops `*_loop`: once round the corridor and half a lap again; "
              "`default` is the rubble scene with its full textures, `room` the same scene at 30 % "
              "texture contrast, `aliasing` two identical groups of objects in two places "
              "(datasets/synthetic/aliasing.json). Target: precision 100 %, recall >= 80 %, higher "
              "recall at 100 % precision than `bow`, loops within 2 cm and 1 degree, faces <= 15 "
              "ms a keyframe, verification <= 30 ms a candidate.\n")
            w("| sequence | method | keyframes | with a true loop | accepted | true / false | "
              "precision | recall | recall at 100 % precision | loop error [mm / deg] | "
              "faces a keyframe | faces / retrieval [ms a keyframe] | verification [ms a "
              "candidate] |")
            w("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
            for r in rows:
                for name, m in r["methods"].items():
                    truth = r.get("has_ground_truth", False)
                    err = "-"
                    if truth and m.get("loop_translation_error_m") is not None:
                        err = f"{1000 * m['loop_translation_error_m']:.1f} / {m['loop_rotation_error_deg']:.2f}"
                    t = m["ms_per_keyframe"]
                    faces = m["faces"]["faces"] / max(1, m["keyframes"])
                    w(f"| {r['sequence']} | {name} | {m['keyframes']} | "
                      f"{m.get('queries_with_true_loop', '-')} | {m['accepted']} | "
                      f"{m.get('true_positives', '-')} / {m.get('false_positives', '-')} | "
                      f"{100 * m['precision']:.0f} % | {100 * m['recall']:.0f} % | "
                      f"{100 * m['recall_at_full_precision']:.0f} % | {err} | "
                      f"{faces if name != 'bow' else 0:.1f} | {t['faces']:.1f} / {t['retrieval']:.1f} | "
                      f"{m.get('verification_ms_per_candidate', 0):.1f} |")
            w("")
    retrieval = os.path.join(results, "raw", "retrieval.json")
    if os.path.exists(retrieval):
        with open(retrieval) as f:
            data = json.load(f)
        w("Candidate retrieval over a synthetic place database (`cairn_place_retrieval_bench`, "
          "Google Benchmark; target <= 5 ms with 1,000 places, <= 20 ms with 10,000):\n")
        w("| benchmark | what | time per query [ms] |")
        w("|---|---|---|")
        for b in data.get("benchmarks", []):
            w(f"| {b['name']} | {b.get('label', '')} | {benchmark_ms(b):.2f} |")
        w("")
    faces_file = os.path.join(results, "raw", "faces.jsonl")
    if os.path.exists(faces_file):
        lines = [json.loads(line) for line in open(faces_file) if line.strip().startswith("{")]
        counts = [l for l in lines if "regions_per_frame" in l]
        visits = [l for l in lines if "visits" in l]
        if counts:
            w("### Landmark faces per frame (`cairn_face_bench`)\n")
            w("Every 10th (real: 5th) frame; `purity`: the share of a face's pixels on its majority "
              "true face (synthetic only), `single`: the share of true faces found as one face "
              "rather than several. The default settings (RGB, threshold 20 at quarter size), and "
              "the chroma space (CIELab a, b and L / 4) on the real frames.\n")
            w("| sequence | colour space | regions | faces | not planar | without depth | purity | "
              "single | ms a frame |")
            w("|---|---|---|---|---|---|---|---|---|")
            for l in counts:
                purity = f"{l['purity']:.2f}" if "purity" in l else "-"
                single = f"{l['true_faces_with_one_face']:.2f}" if "purity" in l else "-"
                w(f"| {os.path.basename(l['sequence'].rstrip('/'))} | {l['colour_space']} | "
                  f"{l['regions_per_frame']:.1f} | {l['faces_per_frame']:.1f} | "
                  f"{l['not_planar_per_frame']:.1f} | {l['without_depth_per_frame']:.1f} | {purity} | "
                  f"{single} | {l['ms_median']:.1f} |")
            w("")
        if visits:
            w("The seed's experiment (Tables 1-2) between two visits of one place (frame 0 of the "
              "loop and the frame one lap later): of the faces of the first visit with a true partner among the "
              "second's (same majority true face), how many have that partner at the lowest "
              "combined (colour + shape) disparity, the lowest colour, the lowest shape:\n")
            w("| sequence | faces (visits) | with a true partner | lowest combined | lowest colour | "
              "lowest shape |")
            w("|---|---|---|---|---|---|")
            for v, c in zip(visits, [l for l in counts if "purity" in l]):
                w(f"| {os.path.basename(c['sequence'].rstrip('/'))} | {v['faces'][0]} / {v['faces'][1]} | "
                  f"{v['with_true_partner']} | {v['partner_lowest_combined']} | "
                  f"{v['partner_lowest_colour']} | {v['partner_lowest_shape']} |")
            w("")
    return md


def discussion(results, groups):
    md = []
    w = md.append
    faster, slower, objective_misses = [], [], []
    for name in TABLE_ORDER:
        gt, g2, _ = REFERENCE_TIMES[name]
        d = find(groups, "files", name, "default")
        c = find(groups, "files", name, "g2o")
        if d and d["median"]:
            (faster if gt / d["median"] >= 2 else slower).append(
                f"{display(name)} vs GTSAM {gt / d['median']:.2f}x")
        if c and c["median"]:
            (faster if g2 / c["median"] >= 2 else slower).append(
                f"{display(name)} vs g2o {g2 / c['median']:.2f}x")
    for g in groups:
        refs = {"g2o": CHI2_MIN, "se-sync": SESYNC_FSTAR}.get(g["objective_kind"])
        if g["objective_kind"] == "default" and g["dimension"] == 2:
            refs = CHI2_MIN
        if not refs or g["name"] not in refs or g["objective"] is None:
            continue
        if check(g["objective"], refs[g["name"]]) == "**HIGHER**":
            objective_misses.append(f"{display(g['name'])} ({g['objective_kind']}: "
                                    f"{fnum(g['objective'])} vs {fnum(refs[g['name']])})")
    failures = [f"{display(g['name'])} ({g['objective_kind']})" for g in groups
                if g["failures"] or not g["usable"]]

    w("## Discussion\n")
    w("**Comparison with GTSAM and g2o.** Neither library is packaged in Debian 12, so the "
      "comparison uses the figures quoted in the issue (measured on \"a machine of this kind\"; "
      "noisy, compare orders of magnitude). Target (ratio >= 2) met: "
      + (", ".join(faster) if faster else "nowhere") + ". Not met: "
      + (", ".join(slower) if slower else "none") + ".\n")
    if objective_misses:
        w("**Objectives above the reference minimum** (a local minimum or an early stop): "
          + "; ".join(objective_misses) + ".\n")
    else:
        w("**Objectives.** Every run with a reference minimum (g2o chi2 REFERENCE §3.3, SE-Sync "
          "f* §3.1, 2D default = chi2) reached it within a relative 1e-4 or went lower; no local "
          "minimum and no divergence with the default settings.\n")
    if failures:
        w("**Failed or unusable runs:** " + ", ".join(failures) + ".\n")

    reports = sorted(f for f in os.listdir(results) if f.startswith("ceres_report_"))
    if reports:
        w("**Where the time goes** (one `cairn optimize FILE -q -v` run each; Ceres' report, "
          "seconds):\n")
        w("| file | chordal init | Ceres total | linear solver | Jacobian & residual evaluation "
          "| LM iterations | linear solver share of the solve |")
        w("|---|---|---|---|---|---|---|")
        for f in reports:
            s = ceres_stages(os.path.join(results, f))
            if "Total" not in s:
                continue
            share = s.get("Linear solver", 0) / s["Total"] if s["Total"] else 0
            w(f"| {display(f[len('ceres_report_'):-4])} | {fsec(s.get('chordal'))} | "
              f"{fsec(s['Total'])} | {fsec(s.get('Linear solver'))} | "
              f"{fsec(s.get('Jacobian & residual evaluation'))} | {s.get('iterations', '-')} | "
              f"{share:.0%} |")
        w("")
    md += measured_findings(results, groups)
    w("Older analysis, dated and attributed, whose figures are not regenerated: "
      "[docs/benchmark_notes.md](benchmark_notes.md).\n")
    return md


def measured_findings(results, groups):
    """Statements that follow from this run's numbers alone (nothing here is fixed prose)."""
    md = []
    w = md.append
    w("**What this run shows** (each line computed from the tables above):\n")
    usable = [g for g in groups if g["suite"] == "files" and g["iterations"] is not None]
    if usable:
        its = sorted(int(g["iterations"]) for g in usable)
        w(f"- Levenberg-Marquardt iterations on the shared files from the chordal start: "
          f"{its[0]}-{its[-1]} (median {its[len(its) // 2]}).")
    two_d = [g for g in groups if g["suite"] == "files" and g["objective_kind"] == "default"
             and g["dimension"] == 2 and g["median"] and g["read"] is not None]
    if two_d:
        shares = sorted(g["read"] / g["median"] for g in two_d)
        w(f"- 2D files: reading the g2o text takes {shares[0]:.0%}-{shares[-1]:.0%} of the whole "
          f"process ({len(two_d)} files), so process start and parsing are a visible part of the total.")
    reports = sorted(f for f in os.listdir(results) if f.startswith("ceres_report_"))
    shares = []
    for f in reports:
        s = ceres_stages(os.path.join(results, f))
        if s.get("Total"):
            shares.append((s.get("Linear solver", 0) / s["Total"], display(f[len("ceres_report_"):-4])))
    if shares:
        shares.sort()
        w(f"- 3D solves (Ceres): the sparse linear solver takes {shares[0][0]:.0%} ({shares[0][1]}) "
          f"to {shares[-1][0]:.0%} ({shares[-1][1]}) of Ceres' time.")
    odometry = os.path.join(results, "raw", "odometry.jsonl")
    if os.path.exists(odometry):
        rows = [json.loads(line) for line in open(odometry) if line.strip().startswith("{")]
        real = [r for r in rows if "method" in r]
        for sequence in sorted({r.get("sequence", "") for r in real}):
            of_sequence = {r["method"]: r for r in real if r.get("sequence", "") == sequence}
            opencv = {k: v for k, v in of_sequence.items() if not k.startswith("cairn")}
            for name, r in of_sequence.items():
                if not name.startswith("cairn") or not opencv:
                    continue
                better_ate = [k for k, o in opencv.items() if r["ate_rmse_m"] < o["ate_rmse_m"]]
                better_rpe = [k for k, o in opencv.items()
                              if r.get("rpe_1s_translation_rmse_m", 1e9) < o.get("rpe_1s_translation_rmse_m", 0)]
                faster = [k for k, o in opencv.items() if r["ms_per_frame_median"] < o["ms_per_frame_median"]]
                w(f"- {sequence}, {name}: ATE {1000 * r['ate_rmse_m']:.2f} mm, lower than "
                  f"{len(better_ate)} of {len(opencv)} OpenCV methods ({', '.join(better_ate) or 'none'}); "
                  f"RPE 1 s lower than {len(better_rpe)} of {len(opencv)}; faster than "
                  f"{', '.join(faster) or 'none'}.")
        synthetic = [r for r in rows if "synthetic" in r]
        if synthetic:
            met = [f"{r['synthetic']}/{r['sensor']}" for r in synthetic if r["cluster_recall"] >= 0.85]
            drift = max(r["final_error_percent"] for r in synthetic)
            w(f"- Synthetic sequences: cluster recall at least the seed's 85 % on {len(met)} of "
              f"{len(synthetic)} ({', '.join(met) or 'none'}); the largest final drift is "
              f"{drift:.2f} % of the path (target 1 %).")
    w("- The machine is shared: the min-max spread of each row says how noisy it was; compare "
      "ratios measured in one run, not absolute times across runs.\n")
    return md


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--results", required=True, help="BUILD_DIR/bench-results")
    parser.add_argument("--output", help="write the full report here (docs/benchmarks.md)")
    args = parser.parse_args()
    results = os.path.abspath(args.results)
    repo = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

    groups = load_runs(results)
    with open(os.path.join(results, "summary.csv"), "w", newline="") as f:
        fields = ["suite", "name", "objective_kind", "poses", "edges", "n", "failures", "median",
                  "min", "max", "read", "init", "solve", "iterations", "objective", "rss_mb",
                  "termination", "usable"]
        writer = csv.DictWriter(f, fieldnames=fields, extrasaction="ignore")
        writer.writeheader()
        for g in groups:
            writer.writerow(g)

    body = tables(results, groups)
    with open(os.path.join(results, "results.md"), "w") as f:
        f.write("\n".join(body) + "\n")

    if args.output:
        m = machine(repo)
        with open(os.path.join(results, "machine.json"), "w") as f:
            json.dump(m, f, indent=2)

        def read(name, default=""):
            try:
                with open(os.path.join(results, name)) as fh:
                    return fh.read().strip()
            except OSError:
                return default

        command = read("command.txt", "bench/run_benchmarks.sh BUILD_DIR")
        started = read("started.txt")
        load = read("loadavg.txt")
        doc = [
            "# Benchmarks",
            "",
            "Generated by `bench/make_report.py` from the results of `" + command + "` "
            "(`scripts/cairn.sh bench` runs the same script on `build/`). Do not edit by hand: "
            "re-run the script.",
            "",
            "## Machine and software",
            "",
            f"- Date: {started or datetime.datetime.now().strftime('%Y-%m-%d %H:%M %Z')}"
            + (f" (report written {datetime.datetime.now().strftime('%Y-%m-%d %H:%M')})"
               if started else ""),
            f"- CPU: {m['cpu']}, {m['cpus']} CPUs ({m['threads_per_core']} thread(s) per core)"
            + (f", max {m['mhz']} MHz" if m["mhz"] else ""),
            f"- RAM: {m['ram_gib']:.1f} GiB",
            f"- OS: {m['os']}, kernel {m['kernel']}",
            f"- Compiler: {m['gxx']}, CMake Release build (-O3 -DNDEBUG)",
            "- Debian packages: " + ", ".join(f"{k} {v}" for k, v in m["packages"].items()),
            f"- BLAS/LAPACK used by SuiteSparse: {m['blas']}",
            f"- Cairn commit: {m['commit']}",
            "- Solver threads: 1 (the CLI default)",
            f"- Load average during the run (1/5/15 min, start and end): {load or 'not recorded'}; "
            "the machine is shared, so the numbers are noisy.",
            "",
            "## Method",
            "",
            "- Shared benchmark files: every `shared/datasets/posegraph/{3d,2d}/*.g2o`, run as a "
            "whole process, `cairn optimize FILE -q --stats-json STATS.json` (default settings; "
            f"median of {read('repeats.txt', '5')} runs, min and max in brackets), timed from "
            "outside (fork to exit, bash's EPOCHREALTIME read without a fork), peak RSS from GNU time "
            "`%M` in one extra run. The objective, iterations and the "
            "init/solve split come from the JSON. The six files of the issue's table run again with "
            "`--objective g2o` (g2o's chi2, to compare with g2o) and seven files with "
            "`--objective se-sync` (to compare with SE-Sync's certified f*).",
            "- Synthetic spheres of 1k, 10k and 100k poses (and a 10k grid and 10k Manhattan "
            "world) from `cairn graph-sim --kind KIND --poses N`, timed the same way.",
            "- The incremental replay and the micro-benchmarks are the programs in `bench/`.",
            "",
            "## Results",
            "",
        ]
        doc += body
        doc += discussion(results, groups)
        with open(args.output, "w") as f:
            f.write("\n".join(doc).rstrip() + "\n")
    print(os.path.join(results, "results.md"), file=sys.stderr)


if __name__ == "__main__":
    main()
