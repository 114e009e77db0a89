"""Throughput of ``liftpin sweep``: predictions per minute on a local Dask cluster (issue 16).

Run: ``python benchmarks/sweep_throughput.py [POPULATION.toml] [--workers 2]`` (default: the demo,
pipelines/population_demo.toml, 8 people on the 2D reference task). The sweep runs from scratch in a temporary
folder, with an empty compiled-library cache (``LIFTPIN_CACHE``; every new person compiles, as in a real
sweep; ``--warm-cache`` keeps the user's cache); the script prints the throughput and the per-sample build and
solve times, saves them in benchmarks/results/sweep_throughput.json and writes the table between
``<!-- sweep:start -->`` and ``<!-- sweep:end -->`` in README.md. Earlier rows of the table are kept (a row of the
same commit, population, workers and cache is replaced), so the numbers before and after a change to the
solver stay side by side.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import shutil
import tempfile
from datetime import UTC, datetime
from pathlib import Path

import pandas as pd

from liftpin.sweep import load_population, run_sweep
from readme_blocks import machine, read_block, tree_commit, write_block

REPO = Path(__file__).resolve().parents[1]
HEADER = ("| date (UTC) | commit | population | samples | workers | compile cache | converged | wall [s] | "
          "predictions/min | median sample [s] | median build [s] | median solve [s] |")
RULE = "|---|---|---|---|---|---|---|---|---|---|---|---|"


def measure(population: Path, workers: int, warm_cache: bool = False, keep: Path | None = None) -> dict:
    spec = load_population(population)
    with tempfile.TemporaryDirectory(prefix="liftpin-sweep-bench-") as tmp:
        out = Path(tmp) / "out"
        saved = os.environ.get("LIFTPIN_CACHE")
        if not warm_cache:  # the workers inherit the environment
            os.environ["LIFTPIN_CACHE"] = str(Path(tmp) / "cache")
        try:
            summary = run_sweep(spec, out, workers=workers, progress=True)
        finally:
            if saved is None:
                os.environ.pop("LIFTPIN_CACHE", None)
            else:
                os.environ["LIFTPIN_CACHE"] = saved
        df = pd.read_parquet(out / "results.parquet")
        if keep is not None:  # the figures and summary of the measured sweep (e.g. for the README)
            keep.mkdir(parents=True, exist_ok=True)
            for name in ("percent_capable.png", "distributions.png", "summary.json", "results.parquet"):
                if (out / name).exists():
                    shutil.copy2(out / name, keep / name)
    attempted = df[df["status"] != "invalid_subject"]
    return {
        "date_utc": datetime.now(UTC).strftime("%Y-%m-%d %H:%M"),
        "commit": tree_commit(),
        "machine": f"{machine()} ({platform.machine()}, python {platform.python_version()})",
        "population": population.name,
        "task": spec.base_task.study.name,
        "samples": summary["samples"],
        "workers": workers,
        "compile_cache": "warm" if warm_cache else "empty",
        "engine": summary["engine"],
        "converged": summary["converged"],
        "solves": summary["solves_this_run"],
        "wall_s": summary["wall_s_this_run"],
        "throughput_per_min": summary["throughput_per_min"],
        "median_sample_s": float(attempted["wall_s"].median()),
        "median_build_s": float(attempted["build_s"].median()),
        "median_solve_s": float(attempted["solve_s"].median()),
    }


def _row(m: dict) -> str:
    return (f"| {m['date_utc']} | `{m['commit']}` | `{m['population']}` ({m['task']}) | {m['samples']} | "
            f"{m['workers']} | {m['compile_cache']} | {m['converged']} | {m['wall_s']:.0f} | "
            f"**{m['throughput_per_min']:.2f}** | "
            f"{m['median_sample_s']:.1f} | {m['median_build_s']:.1f} | {m['median_solve_s']:.1f} |")


def update_readme(m: dict, readme: Path = REPO / "README.md") -> None:
    body = read_block("sweep", readme)
    old = [line for line in body.splitlines() if line.startswith("| ") and not line.startswith("| date")]
    def same(row: str) -> bool:
        cols = [c.strip() for c in row.strip().strip("|").split("|")]
        return (len(cols) > 4 and cols[1] == f"`{m['commit']}`" and cols[2].startswith(f"`{m['population']}`")
                and cols[4] == str(m["workers"]) and cols[5] == m["compile_cache"])

    rows = [r for r in old if not same(r)]
    rows.append(_row(m))
    table = "\n".join([HEADER, RULE, *rows])
    write_block("sweep", table, readme)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("population", nargs="?", type=Path, default=REPO / "pipelines" / "population_demo.toml")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--warm-cache", action="store_true", help="keep the compiled libraries of earlier runs")
    parser.add_argument("--keep", type=Path, default=None, metavar="DIR",
                        help="copy the sweep's results, figures and summary.json into DIR")
    parser.add_argument("--no-readme", action="store_true", help="print only; leave README.md alone")
    args = parser.parse_args()
    m = measure(args.population, args.workers, args.warm_cache, args.keep)
    print(f"{m['throughput_per_min']:.2f} predictions/min on {m['engine']} ({m['converged']} of {m['samples']} "
          f"converged, {m['solves']} solves in {m['wall_s']:.0f} s; per sample median {m['median_sample_s']:.1f} s: "
          f"build {m['median_build_s']:.1f} s, solve {m['median_solve_s']:.1f} s)")
    out = REPO / "benchmarks" / "results" / "sweep_throughput.json"
    history = json.loads(out.read_text()) if out.exists() else []
    history.append(m)
    out.write_text(json.dumps(history, indent=2) + "\n")
    print(f"wrote {out}")
    if not args.no_readme:
        update_readme(m)
        print(f"wrote the table in {REPO / 'README.md'}")


if __name__ == "__main__":
    main()
