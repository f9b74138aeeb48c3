#!/usr/bin/env python3
"""Runs build/bench/bench_cref with interleaved repetitions and prints the median M samples/s of each contender and
their ratios per case (voxel type, interpolation, view): the packet kernel and today's kernel against cref.c, and
the packet kernel against today's kernel (docs/performance.md, "Against the plain C loop").

Usage: bench/cref_ratios.py [--repetitions N] [--filter REGEX] [--binary build/bench/bench_cref] [--json out.json]"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

VIEWS = ("axis-z", "oblique", "axis-x", "axis-y")  # bench_cref's view argument
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def parse_args():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--repetitions", type=int, default=5)
    p.add_argument("--filter", default=".")
    p.add_argument("--binary", default=os.path.join(ROOT, "build", "bench", "bench_cref"))
    p.add_argument("--json", help="also write the medians and ratios here")
    p.add_argument("--counter", default="Msamples/cpu_s",
                   help="Msamples/cpu_s (per CPU second of the process: robust on a shared machine) or Msamples/s")
    p.add_argument("--raw", help="keep Google Benchmark's JSON output here")
    p.add_argument("--from-json", help="read a Google Benchmark JSON output instead of running the binary")
    return p.parse_args()


def main():
    args = parse_args()
    runs = json.load(open(args.from_json))["benchmarks"] if args.from_json else run_binary(args)
    report(args, runs)


def run_binary(args):
    # idle OpenMP threads of cref.c sleep instead of spinning, so CPU time counts its work only
    env = dict(os.environ, OMP_WAIT_POLICY=os.environ.get("OMP_WAIT_POLICY", "passive"))
    with tempfile.NamedTemporaryFile(suffix=".json") as out:
        path = args.raw or out.name
        subprocess.run([args.binary, "--benchmark_enable_random_interleaving=true",
                        f"--benchmark_repetitions={args.repetitions}", f"--benchmark_filter={args.filter}",
                        f"--benchmark_out={path}", "--benchmark_out_format=json"],
                       check=True, stdout=sys.stderr, env=env)
        return json.load(open(path))["benchmarks"]


def report(args, runs):
    rates = {}
    for run in runs:
        if run.get("run_type") != "iteration":
            continue
        name = run["run_name"].split("/min_time")[0].split("/real_time")[0]
        rates.setdefault(name, []).append(run[args.counter])
    medians = {name: statistics.median(values) for name, values in rates.items()}
    contenders = {"cref": "BM_Cref/u16:{u}/nearest:{n}/view:{o}",
                  "scalar": "BM_Kernel/variant:0/u16:{u}/nearest:{n}/view:{o}",
                  "packet": "BM_Kernel/variant:1/u16:{u}/nearest:{n}/view:{o}",
                  "packet_no_gather": "BM_Kernel/variant:2/u16:{u}/nearest:{n}/view:{o}",
                  "packet_no_gate": "BM_Kernel/variant:6/u16:{u}/nearest:{n}/view:{o}",
                  "packet_gate_forced": "BM_Kernel/variant:7/u16:{u}/nearest:{n}/view:{o}",
                  "sampling_only": "BM_SamplingOnly/nearest:{n}/view:{o}"}
    rows = []
    print(f"median of {args.repetitions} interleaved repetitions, {args.counter}")
    print("| case | cref.c | visibility.cl | packet | packet, no gathers | sampling-only | packet / cref | "
          "visibility.cl / cref | packet / visibility.cl | packet, no gate / cref | packet / packet, no gate | "
          "gate forced / no gate |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for u in (0, 1):
        for n in (0, 1):
            for o in (0, 2, 3, 1):
                got = {k: medians.get(v.format(u=u, n=n, o=o)) for k, v in contenders.items()}
                if u == 1:
                    got["sampling_only"] = None  # the ceiling is measured on uint8 only
                if got["scalar"] is None and got["packet"] is None:
                    continue
                ratio = lambda a, b: (got[a] / got[b]) if got[a] and got[b] else None
                row = {"u16": u, "nearest": n, "view": VIEWS[o], **got, "packet_over_cref": ratio("packet", "cref"),
                       "scalar_over_cref": ratio("scalar", "cref"), "packet_over_scalar": ratio("packet", "scalar"),
                       "no_gate_over_cref": ratio("packet_no_gate", "cref"),
                       "packet_over_no_gate": ratio("packet", "packet_no_gate"),
                       "forced_over_no_gate": ratio("packet_gate_forced", "packet_no_gate")}
                rows.append(row)
                fmt = lambda x, d=1: "–" if x is None else f"{x:.{d}f}"
                case = f"{'u16' if u else 'u8'} {'nearest' if n else 'trilinear'} {VIEWS[o]}"
                print(f"| {case} | {fmt(got['cref'])} | {fmt(got['scalar'])} | {fmt(got['packet'])} | "
                      f"{fmt(got['packet_no_gather'])} | {fmt(got['sampling_only'])} | "
                      f"{fmt(row['packet_over_cref'], 2)} | {fmt(row['scalar_over_cref'], 2)} | "
                      f"{fmt(row['packet_over_scalar'], 2)} | {fmt(row['no_gate_over_cref'], 2)} | "
                      f"{fmt(row['packet_over_no_gate'], 2)} | {fmt(row['forced_over_no_gate'], 2)} |")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"repetitions": args.repetitions, "counter": args.counter, "medians": medians, "rows": rows}, f,
                  indent=1)


if __name__ == "__main__":
    main()
