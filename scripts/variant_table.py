#!/usr/bin/env python3
"""Fly GRBFN setting variants on the same draws of an unsplit sweep file, and tabulate them.

A sweep parameter would change the sampler's draws (one more value per sample), so each
variant is instead a copy of the file whose base scenario carries the variant's
``controller: {grbf: ...}`` block; P and ``p_inner`` fly once, beside the default.  Prints,
per variant, how often it beats P and ``p_inner`` on alpha RMS, mu_dot RMS and max |beta|,
the runs unstable or stopped early where P completes without being flagged itself, the
runs commanding faster than a rate limit, and those with a surface moving at its rate
limit, in more than 1 % of their frames, and the medians.  Its table of the
disturbed tuning rolls came from (its rows of options issue 32 deleted are not in the
default set any more)::

    .venv/bin/python scripts/variant_table.py suites/envelope_disturbed_tuning out/variants

Variants are ``name=JSON`` (the ``grbf`` settings to override), flown after the
defaults; without any, those of :data:`VARIANTS`.
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

import pandas as pd
from ruamel.yaml import YAML

from nfc.campaign.tune import MAX_CMD_LIMIT_FRAC, SURFACES
from nfc.resources import scenario_path
from suite_table import METRICS, fails_where_p_calm, wins  # scripts/, on the path when run

VARIANTS = {
    "default": {},
    "learning_rate / 2": {"learning_rate_scale": 0.5},
    "saturation ignore": {"saturation": "ignore"},
    "network off, saturation rate": {"learning_rate": 1e-4, "error_threshold": 100.0},
}


def write_variants(sweep: Path, variants: dict, where: Path) -> list[Path]:
    """One sweep file per variant in ``where``, each on its own copy of the base scenario."""
    yaml = YAML(typ="safe")
    spec = yaml.load(sweep.read_text(encoding="utf-8"))
    base = yaml.load((sweep.parent / spec["base"]).read_text(encoding="utf-8"))
    where.mkdir(parents=True, exist_ok=True)
    files = []
    for k, (name, grbf) in enumerate(variants.items()):
        controller = base.get("controller", {})
        scenario = dict(base, controller={**controller, "grbf": {**controller.get("grbf", {}),
                                                                 **grbf}})
        (where / f"base{k}.yaml").write_text(json.dumps(scenario), encoding="utf-8")
        variant = dict(spec, name=f"{spec['name']}-v{k}", base=f"base{k}.yaml",
                       controllers=["p", "p_inner", "grbf"] if k == 0 else ["grbf"])
        files.append(where / f"v{k}.yaml")
        files[-1].write_text(json.dumps(variant), encoding="utf-8")
    return files


def rate_limited(g: pd.DataFrame, key: str) -> str:
    """Runs of ``g`` whose ``<surface><key>`` fraction of frames exceeds 1 % on a surface."""
    return str(int((g[[f"{s}{key}" for s in SURFACES]].max(axis=1) > MAX_CMD_LIMIT_FRAC).sum()))


def row(g: pd.DataFrame, p: pd.DataFrame, pi: pd.DataFrame) -> list[str]:
    worse, calm = fails_where_p_calm(g, p)
    return [f"{wins(g, p):.0%}", f"{wins(g, pi):.0%}", f"{worse} of {calm}",
            rate_limited(g, "_cmd_rate_limit_frac"),
            rate_limited(g, "_rate_limit_frac")] + [f"{g[m].median():.3g}" for m in METRICS]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sweep", help="an unsplit sweep file, or a shipped one by name")
    parser.add_argument("out", type=Path, help="directory for the variant files and sweeps")
    parser.add_argument("--variant", action="append", metavar="NAME=JSON",
                        help="instead of the default set, after the defaults (repeatable)")
    args = parser.parse_args(argv)
    variants = {"default": {}, **dict((v.split("=", 1)[0], json.loads(v.split("=", 1)[1]))
                                      for v in args.variant)} if args.variant else VARIANTS
    files = write_variants(scenario_path(args.sweep), variants, args.out / "files")
    nfc = Path(sys.executable).with_name("nfc")
    subprocess.run([str(nfc), "sweep", *map(str, files), "--out", str(args.out / "runs"),
                    "--no-plots", "--quiet"], check=True, stdout=subprocess.DEVNULL)
    tables = [pd.read_csv(args.out / "runs" / f.stem / "results.csv") for f in files]
    by = {c: g.set_index("sample") for c, g in tables[0].groupby("controller")}  # p, p_inner
    print("| GRBFN variant | beats P on all three | beats p_inner | unstable where P "
          "completes unflagged | commands beyond the rate limit > 1 % | surfaces at the rate "
          "limit > 1 % | median alpha RMS [deg] | median mu_dot RMS [deg/s] | median max abs "
          "beta [deg] |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name, t in zip(variants, tables):
        g = t[t["controller"] == "grbf"].set_index("sample")
        print(f"| {name} | " + " | ".join(row(g, by["p"], by["p_inner"])) + " |")
    for base in ("p", "p_inner"):
        print(f"| ({base}) | | | | {rate_limited(by[base], '_cmd_rate_limit_frac')} | "
              f"{rate_limited(by[base], '_rate_limit_frac')} | " + " | ".join(
                  f"{by[base][m].median():.3g}" for m in METRICS) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
