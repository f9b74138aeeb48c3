#!/usr/bin/env python3
"""Runs the TF-search comparison of docs/search.md (GA with several metrics, heuristic, gradient) and writes the
table (docs/search_results.md), its CSV (docs/search_results.csv) and the pictures (docs/images/search10_*).

Usage: scripts/search_results.py [--vishist build/vishist] [--work DIR] [--views 1,8] [--scales 2,0.5]
                                 [--datasets engine,cthead,...] [--methods ga-emd,...] [--no-images]
Rows that already have a report in --work are not rerun (the table can be built up over several calls).
Independent of the engine: L1 (whole and outside the interval) and the increase are recomputed here from the
histograms in the reports; control points are counted in the result TF files.
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.path.join(ROOT, "..", "shared", "data")

# name, volume, interval (the first three as in the earlier docs/search.md; the last two chosen on their histograms)
DATASETS = [
    ("engine", "engine/engine.nhdr", 0.75, 0.85),
    ("cthead", "cthead/CThead.nhdr", 0.65, 0.75),
    ("mri_colin27", "mri_colin27/ch2.nhdr", 0.35, 0.5),
    ("lidc2_chest_ct", "lidc2_chest_ct/LIDC2.nhdr", 0.4, 0.5),
    ("headsq_quarter_mri", "headsq_quarter_mri/headsq_quarter.nhdr", 0.3, 0.45),
]
METHODS = {
    "ga-emd": ["--method", "ga", "--metric", "emd"],
    "ga-emd-hat": ["--method", "ga", "--metric", "emd-hat"],
    "ga-l1": ["--method", "ga", "--metric", "l1"],
    "heuristic": ["--method", "heuristic", "--metric", "l1"],
    "gradient": ["--method", "gradient", "--metric", "l1"],
}
SETTINGS = ["--ray-spacing", "2"]  # 2 busy cores: a quarter of the rays
START_TF = {"opacity": [[0, 0], [1, 0.1]], "color": [[0, 1, 1, 1], [1, 1, 0.8, 0.6]]}


def run(cmd, log):
    t0 = time.time()
    with open(log, "w") as f:
        r = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT)
    if r.returncode != 0:
        sys.stderr.write("failed (%d): %s\n  see %s\n" % (r.returncode, " ".join(cmd), log))
        return None
    return time.time() - t0


def interval_bins(bins, x0, x1):
    out = []
    for b in range(bins):
        if b / bins <= x1 and ((b + 1) / bins > x0 or (b == bins - 1 and x0 >= 1.0)):
            out.append(b)
    return out


def view_list(report, key):
    """The per-view histograms of a report entry (a list of lists for multi-view reports)."""
    if isinstance(report.get("views"), list) and report["views"] and key in report["views"][0]:
        return [v[key] for v in report["views"]]  # a multi-view report: every view's histograms
    h = report[key] if key == "goal" else report[key]["histogram"]
    return h if h and isinstance(h[0], list) else [h]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--vishist", default=os.path.join(ROOT, "build", "vishist"))
    ap.add_argument("--work", default="/tmp/vishist_search_results")
    ap.add_argument("--views", default="1,8")
    ap.add_argument("--scales", default="2,0.5")
    ap.add_argument("--datasets", default=",".join(d[0] for d in DATASETS))
    ap.add_argument("--methods", default=",".join(METHODS))
    ap.add_argument("--no-images", action="store_true")
    ap.add_argument("--collect-only", action="store_true", help="run nothing: tabulate the reports already in --work")
    args = ap.parse_args()
    os.makedirs(args.work, exist_ok=True)
    vh = args.vishist
    start_tf = os.path.join(args.work, "start.tf.json")
    with open(start_tf, "w") as f:
        json.dump(START_TF, f)
    rows = []
    wanted = args.datasets.split(",")
    for views, (name, rel, x0, x1) in [(v, d) for v in [int(x) for x in args.views.split(",")] for d in DATASETS]:
        if name not in wanted:
            continue
        vol = os.path.join(DATA, rel)
        if True:
            hist = os.path.join(args.work, "%s.v%d.hist.json" % (name, views))
            if not os.path.exists(hist):
                cmd = [vh, "histogram", vol, "--tf", start_tf, "--json", hist] + SETTINGS
                if views > 1:
                    cmd += ["--views", str(views)]
                if run(cmd, hist + ".log") is None:
                    continue
            for scale in [float(s) for s in args.scales.split(",")]:
                tag = "%s.v%d.s%g" % (name, views, scale)
                goal = os.path.join(args.work, tag + ".goal.json")
                if not os.path.exists(goal):
                    cmd = [vh, "goal", hist, "--interval", str(x0), str(x1), "--scale", str(scale), "-o", goal]
                    if views > 1:
                        cmd += ["--all-views"]
                    if run(cmd, goal + ".log") is None:
                        continue
                for method in args.methods.split(","):
                    out_tf = os.path.join(args.work, "%s.%s.tf.json" % (tag, method))
                    report = os.path.join(args.work, "%s.%s.report.json" % (tag, method))
                    if not os.path.exists(report) and args.collect_only:
                        continue
                    if not os.path.exists(report):
                        cmd = [vh, "optimize", vol, "--goal", goal, "--tf", start_tf, "-o", out_tf, "--report", report,
                               "--seed", "1"] + METHODS[method] + SETTINGS
                        if run(cmd, report + ".log") is None:
                            continue
                    with open(report) as f:
                        r = json.load(f)
                    with open(out_tf) as f:
                        tf = json.load(f)
                    starts, goals, results = view_list(r, "start"), view_list(r, "goal"), view_list(r, "result")
                    bins = len(goals[0])
                    inside = set(interval_bins(bins, x0, x1))
                    l1 = lambda a, b: sum(abs(p - q) for p, q in zip(a, b))
                    l1_out = lambda a, b: sum(abs(a[i] - b[i]) for i in range(bins) if i not in inside)
                    mass = lambda h: sum(h[i] for i in inside)
                    nv = len(goals)
                    mean = lambda xs: sum(xs) / len(xs)
                    asked = mean([mass(g) / mass(s) for g, s in zip(goals, starts)])
                    reached = mean([mass(h) / mass(s) for h, s in zip(results, starts)])
                    table = tf.get("table")
                    points = len(tf["opacity"])
                    rows.append({
                        "dataset": name, "views": views, "scale": scale, "method": method,
                        "metric": r.get("metric"),
                        "distance_start": r["start"]["distance"], "distance_result": r["result"]["distance"],
                        "l1_start": mean([l1(s, g) for s, g in zip(starts, goals)]),
                        "l1_result": mean([l1(h, g) for h, g in zip(results, goals)]),
                        "l1_outside_start": mean([l1_out(s, g) for s, g in zip(starts, goals)]),
                        "l1_outside_result": mean([l1_out(h, g) for h, g in zip(results, goals)]),
                        "increase_asked": asked, "increase_reached": reached,
                        "control_points": points,
                        "table": "%dx%d" % (table["rows"], table["entries"]) if table else "",
                        "evaluations": r["evaluations"], "wall_seconds": r["wall_seconds"],
                        "views_in_report": nv,
                    })
        write_outputs(rows, args)  # after every dataset: the table grows while the grid runs
    write_outputs(rows, args)
    if not args.no_images:
        images(args, start_tf)


def images(args, start_tf):
    """Renderings (start and each method's result) and histograms for the single-view --scale 2 rows."""
    out = os.path.join(ROOT, "docs", "images")
    vh = args.vishist
    for name, rel, x0, x1 in DATASETS:
        vol = os.path.join(DATA, rel)
        tag = "%s.v1.s2" % name
        pics = [("start", start_tf)] + [(m, os.path.join(args.work, "%s.%s.tf.json" % (tag, m)))
                                        for m in ("ga-l1", "heuristic", "gradient")]
        for label, tf in pics:
            png = os.path.join(out, "search10_%s_render_%s.png" % (name, label))
            if os.path.exists(tf) and not os.path.exists(png):
                run([vh, "render", vol, "--tf", tf, "--size", "200", "200", "-o", png],
                    os.path.join(args.work, os.path.basename(png) + ".log"))
        hists = [os.path.join(args.work, "%s.%s.hist" % (tag, m)) for m in ("ga-l1", "heuristic", "gradient")]
        reports = [os.path.join(args.work, "%s.%s.report.json" % (tag, m)) for m in ("ga-l1", "heuristic", "gradient")]
        if all(os.path.exists(r) for r in reports):
            files, labels = [], []
            for m, r in zip(("ga-l1", "heuristic", "gradient"), reports):
                with open(r) as f:
                    rep = json.load(f)
                if not files:
                    for key, lab in (("start", "start"), ("goal", "goal")):
                        # plot_*: not tag.goal.json, which is the goal file the rows read
                        path = os.path.join(args.work, "%s.plot_%s.json" % (tag, key))
                        h = rep[key] if key == "goal" else rep[key]["histogram"]
                        with open(path, "w") as f:
                            json.dump({"views": [{"yaw": 0, "pitch": 0, "visibility": h}]}, f)
                        files.append(path)
                        labels.append(lab)
                path = os.path.join(args.work, "%s.plot_%s.result.json" % (tag, m))
                with open(path, "w") as f:
                    json.dump({"views": [{"yaw": 0, "pitch": 0, "visibility": rep["result"]["histogram"]}]}, f)
                files.append(path)
                labels.append(m)
            png = os.path.join(out, "search10_%s_histograms.png" % name)
            run([vh, "plot", "histograms"] + files + ["--labels", ",".join(labels), "--style", "line", "--interval",
                                                     str(x0), str(x1), "-o", png],
                os.path.join(args.work, os.path.basename(png) + ".log"))


def fmt(v, spec="%.4g"):
    return "–" if v is None else spec % v


def write_outputs(rows, args):
    csv_path = os.path.join(ROOT, "docs", "search_results.csv")
    md_path = os.path.join(ROOT, "docs", "search_results.md")
    if rows:
        with open(csv_path, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
            w.writeheader()
            w.writerows(rows)
    lines = ["<!-- generated by scripts/search_results.py; do not edit -->",
             "| dataset | views | scale | method | distance start → result | L1 start → result | increase asked / reached "
             "| L1 outside start → result | control points | evaluations | seconds |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append("| %s | %d | %g | %s | %s %s → %s | %s → %s | %s / %s | %s → %s | %s | %d | %.1f |" % (
            r["dataset"], r["views"], r["scale"], r["method"], r["metric"], fmt(r["distance_start"]),
            fmt(r["distance_result"]), fmt(r["l1_start"]), fmt(r["l1_result"]), fmt(r["increase_asked"], "%.3f"),
            fmt(r["increase_reached"], "%.3f"), fmt(r["l1_outside_start"]), fmt(r["l1_outside_result"]),
            str(r["control_points"]) + (" (table %s)" % r["table"] if r["table"] else ""), r["evaluations"],
            r["wall_seconds"]))
    with open(md_path, "w") as f:
        f.write("\n".join(lines) + "\n")
    # The same table inside docs/search.md, between its markers.
    doc_path = os.path.join(ROOT, "docs", "search.md")
    with open(doc_path) as f:
        doc = f.read()
    begin, end = "<!-- results:begin -->", "<!-- results:end -->"
    if begin in doc and end in doc:
        doc = doc[:doc.index(begin) + len(begin)] + "\n" + "\n".join(lines[1:]) + "\n" + doc[doc.index(end):]
        with open(doc_path, "w") as f:
            f.write(doc)
    print("wrote %s (%d rows) and %s" % (md_path, len(rows), csv_path))


if __name__ == "__main__":
    main()
