#!/usr/bin/env python3
"""Writes BENCHMARKS.md from criterion's output.

    python3 benchmarks/regenerate.py            # read target/criterion/**/new/*.json as they are
    python3 benchmarks/regenerate.py --run      # first `cargo bench -p rubfric` (every bench)
    python3 benchmarks/regenerate.py --run --bench persson --bench psd

Standard library only (Python 3.11+). Every criterion benchmark found is listed — a new
`benches/*.rs` appears without any change here — with its median, and the target of
`benchmarks/targets.toml` that matches its id, if any, met or missed (a missed target shows
the reason written in targets.toml). `rubfric run` of the embedded example is timed here
(release binary, median of 3). The side-by-side comparisons of
`benchmarks/compare/results.json` (written by `benchmarks/compare/compare.py`) are added
when present.
"""

import argparse
import datetime
import json
import os
import platform
import re
import statistics
import subprocess
import sys
import tempfile
import time
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CRITERION = ROOT / "target" / "criterion"
TARGETS = ROOT / "benchmarks" / "targets.toml"
COMPARE = ROOT / "benchmarks" / "compare" / "results.json"
OUT = ROOT / "BENCHMARKS.md"


def fmt_time(seconds):
    if seconds is None:
        return "—"
    for unit, scale in (("s", 1.0), ("ms", 1e-3), ("µs", 1e-6), ("ns", 1e-9)):
        if seconds >= scale or unit == "ns":
            value = seconds / scale
            return f"{value:.3g} {unit}" if value < 100 else f"{value:.0f} {unit}"
    return f"{seconds:.3g} s"


def read_criterion():
    """(full id, median s, (low, high) s of the median's interval, measured at)."""
    rows = []
    for estimates in sorted(CRITERION.glob("**/new/estimates.json")):
        meta_file = estimates.parent / "benchmark.json"
        if not meta_file.exists():
            continue
        meta = json.loads(meta_file.read_text())
        median = json.loads(estimates.read_text())["median"]
        interval = median["confidence_interval"]
        rows.append({
            "id": meta.get("full_id") or meta.get("title"),
            "median": median["point_estimate"] * 1e-9,
            "interval": (interval["lower_bound"] * 1e-9, interval["upper_bound"] * 1e-9),
            "when": datetime.datetime.fromtimestamp(estimates.stat().st_mtime),
        })
    return rows


def time_rubfric_run(repeats=3):
    binary = ROOT / "target" / "release" / "rubfric"
    if not binary.exists():
        return None
    times = []
    for _ in range(repeats):
        with tempfile.TemporaryDirectory() as out:
            t0 = time.perf_counter()
            subprocess.run([binary, "run", "--out", out], check=True, cwd=ROOT,
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            times.append(time.perf_counter() - t0)
    return {"id": "cli/rubfric run (embedded example)", "median": statistics.median(times),
            "interval": (min(times), max(times)), "when": datetime.datetime.now()}


def machine_line():
    cpu = platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    try:
        rustc = subprocess.run(["rustc", "--version"], capture_output=True, text=True).stdout.strip()
    except OSError:
        rustc = "rustc unknown"
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    return f"{cpu}, {os.cpu_count()} cores, {platform.system()} {platform.release()}, {rustc}; " \
           f"load average when this file was written: {load}"


def cell(text):
    """Text for a Markdown table cell (a bare `|` would end the cell)."""
    return str(text).replace("|", "\\|")


def status(row, target):
    if target is None or "target_s" not in target:
        return "—", ""
    if row["median"] <= target["target_s"]:
        return "met", ""
    return "**missed**", target.get("reason", "no reason recorded yet in benchmarks/targets.toml")


def comparison_section(lines):
    if not COMPARE.exists():
        lines += ["", "No side-by-side comparison recorded yet: run `benchmarks/compare/compare.py`."]
        return
    r = json.loads(COMPARE.read_text())
    m = r["machine"]
    s, p = r["surface"], r["persson"]
    lines += [
        "",
        f"Recorded {r['date']} on {m['cpu']}, {m['cores']} cores, load average "
        f"{m['load_1min']:.1f} before and {m.get('load_1min_after', float('nan')):.1f} after "
        f"(Python {m['python']}, NumPy {m['numpy']}, SurfaceTopography "
        f"{s['surfacetopography_version']}). Both sides ran in the same run, taking turns "
        f"({s['rounds']} rounds, median of {s['repeats']} repeats each, median over rounds).",
        "",
        "| operation | rubfric | other | ratio (other / rubfric) |",
        "|---|---|---|---|",
    ]
    for key, label in (("psd_s", "radial PSD"), ("stats_s", "rms height + rms slope"),
                       ("read_s", "reading the file")):
        e = s[key]
        lines.append(f"| {label}, {s['grid']} X3P ({s['file']}) | {fmt_time(e['rubfric'])} | "
                     f"SurfaceTopography {fmt_time(e['surfacetopography'])} | "
                     f"{e['ratio']:.2f} |")
    c = p["curve_s"]
    lines.append(f"| Persson μ(v), {p['velocities']} velocities, {p['scales']} scales x "
                 f"{p['angular_nodes']} angles | {fmt_time(c['rubfric'])} | NumPy baseline "
                 f"{fmt_time(c['numpy'])} (modulus table, np.interp) | {c['ratio']:.0f} |")
    if "numpy_formula" in c:
        lines.append(f"| the same curve | {fmt_time(c['rubfric'])} | NumPy baseline "
                     f"{fmt_time(c['numpy_formula'])} (Havriliak-Negami formula) | "
                     f"{c['ratio_formula']:.0f} |")
    ok = lambda x: "met" if x else "**missed**"  # noqa: E731
    lines += [
        "",
        f"Targets of the benchmark issue: rubfric ahead of SurfaceTopography on the PSD of the "
        f"same 2048² file: {ok(s['psd_s']['ratio'] > 1)} ({s['psd_s']['ratio']:.2f}x). At least "
        f"1000 times faster than the NumPy Persson baseline: against the baseline that "
        f"evaluates the compound's formula {ok(c.get('ratio_formula', 0) >= 1000)} "
        f"({c.get('ratio_formula', float('nan')):.0f}x); against the faster baseline that "
        f"interpolates a modulus table {ok(c['ratio'] >= 1000)} ({c['ratio']:.0f}x). rubfric's "
        f"advantage there is its angular tables (computed once per compound, in the preparation "
        f"time, not in the curve); NumPy's vectorised table lookups are the stronger "
        f"baseline. Both sides ran in the same run, so the ratio holds for this load; the "
        f"rubfric curve's figure here ({fmt_time(c['rubfric'])}) comes from the in-process "
        f"example binary, not from criterion.",
    ]
    chk = s["check"]
    lines += [
        "",
        "Checks that the two sides computed the same thing: rms height "
        f"{chk['rms_height_m'][0]:.6e} m (rubfric) vs {chk['rms_height_m'][1]:.6e} m; rms slope "
        f"{chk['rms_slope'][0]:.6f} vs {chk['rms_slope'][1]:.6f}; PSD (converted to Persson's "
        f"convention; SurfaceTopography's bins interpolated log-log at rubfric's) over "
        f"{chk['psd_bins_matched']} of rubfric's {chk['psd_bins'][0]} bins: largest relative "
        f"difference {chk['psd_max_relative_difference']:.1e}. "
        f"Persson curve: largest relative difference of μ between rubfric and the NumPy "
        f"baseline {p['mu_max_relative_difference']:.1e} (μ from {p['mu_range'][0]:.3f} to "
        f"{p['mu_range'][1]:.3f}).",
    ]
    if "refused" in p:
        lines.append(f"**The Persson comparison is not valid: {p['refused']}.**")


def write(rows, targets, notes):
    lines = [
        "# Benchmarks",
        "",
        "Generated by `benchmarks/regenerate.py` from criterion's output; do not edit by hand",
        "(targets and the reasons for missed ones live in `benchmarks/targets.toml`).",
        "",
        f"Machine: {machine_line()}.",
    ]
    if rows:
        first = min(r["when"] for r in rows).strftime("%Y-%m-%d %H:%M")
        last = max(r["when"] for r in rows).strftime("%Y-%m-%d %H:%M")
        lines.append(f"Measured between {first} and {last}.")
    lines += [
        "Timings on this project's machines are taken on 2 cores shared with other builds:",
        "criterion's median is reported (its 95 % interval beside it), and a figure can move",
        "by 10-20 % between runs.",
        "",
        "## Reproduce",
        "",
        "```sh",
        "cargo bench -p rubfric                              # every benchmark (several minutes)",
        "cargo bench -p rubfric --bench persson              # one file: contact, psd, persson, sweep, material, ...",
        "cargo build --release -p rubfric-cli                # for the `rubfric run` row",
        "python3 benchmarks/regenerate.py                    # rewrite this file from target/criterion",
        "benchmarks/compare/setup.sh                         # once: venv with SurfaceTopography + NumPy",
        "benchmarks/.venv/bin/python benchmarks/compare/compare.py   # side-by-side comparisons",
        "```",
        "",
        "## Criterion benchmarks",
        "",
        "| operation | size | benchmark id | median | 95 % interval | target | status |",
        "|---|---|---|---|---|---|---|",
    ]
    reasons = []
    matched = set()
    for row in rows:
        target = next((t for t in targets if re.search(t["match"], row["id"])), None)
        if target is not None:
            matched.add(target["match"])
        mark, reason = status(row, target)
        if reason:
            reasons.append((target.get("operation", row["id"]), row["median"], target, reason))
            mark += f" ({len(reasons)})"
        lo, hi = row["interval"]
        lines.append(
            f"| {cell(target['operation'] if target else row['id'])} | "
            f"{cell(target.get('size', '')) if target else ''} | `{cell(row['id'])}` | {fmt_time(row['median'])} | {fmt_time(lo)} – {fmt_time(hi)} | "
            f"{fmt_time(target.get('target_s')) if target else '—'} | {mark} |")
    if reasons:
        lines += ["", "Missed targets:", ""]
        for i, (op, median, target, reason) in enumerate(reasons, 1):
            lines.append(f"{i}. {op}: {fmt_time(median)} against {fmt_time(target['target_s'])} "
                         f"({target.get('source', '')}). {reason}.")
    unmeasured = [t for t in targets if t["match"] not in matched and "target_s" in t]
    if unmeasured:
        lines += ["", "Targets without a measurement yet:", ""]
        for t in unmeasured:
            lines.append(f"- {t['operation']} ({t.get('size', '')}): target "
                         f"{fmt_time(t['target_s'])}, {t.get('source', '')}; no benchmark "
                         f"matching `{t['match']}` has run.")
    if notes:
        lines += ["", "Notes:", ""] + [f"- {n}" for n in notes]
    lines += ["", "## Side by side: rubfric against SurfaceTopography and a NumPy baseline"]
    comparison_section(lines)
    OUT.write_text("\n".join(lines) + "\n")
    print(f"wrote {OUT.relative_to(ROOT)}: {len(rows)} benchmarks", file=sys.stderr)


def main():
    parser = argparse.ArgumentParser(description="Write BENCHMARKS.md from criterion's output.")
    parser.add_argument("--run", action="store_true", help="run `cargo bench -p rubfric` first")
    parser.add_argument("--bench", action="append", default=[],
                        help="with --run: only these bench files (repeatable)")
    parser.add_argument("--no-cli", action="store_true", help="do not time `rubfric run`")
    args = parser.parse_args()
    if args.run:
        cmd = ["cargo", "bench", "-p", "rubfric"]
        for b in args.bench:
            cmd += ["--bench", b]
        subprocess.run(cmd, check=True, cwd=ROOT)
    config = tomllib.loads(TARGETS.read_text())
    targets, notes = config["target"], config.get("notes", [])
    rows = read_criterion()
    if not args.no_cli:
        cli = time_rubfric_run()
        if cli is not None:
            rows.append(cli)
    write(rows, targets, notes)


if __name__ == "__main__":
    main()
