"""Tables and plots of the CPU-scale DPWM ablation (scripts/ablation-dmc.sh) for docs/results.md.

Reads runs/dmc/<task>/random/<variant>/{eval.json,metrics.csv,config.toml} for every DPWM variant
that finished, copies each eval.json (with its training time) to
docs/results/dmc/<task>/random/ablation/, and writes
docs/results/dmc/ablation.md: raw and normalized MSE per variant next to the study's one-step and
ADM_{K=3} runs (docs/results/dmc/<task>/random/*.json, the same data and evaluation windows) and
the copy / mean references, with each variant's ratio to the paper's DPWM; one plot per task with
`dpwm report`.
"""

import importlib.util
import json
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
RUNS = ROOT / "runs" / "dmc"
OUT = ROOT / "docs" / "results" / "dmc"
IMG = ROOT / "docs" / "img"
DPWM = ROOT / "target" / "release" / "dpwm"
HORIZONS = [1, 16, 100, 200]
# name: (what differs from the paper's DPWM at the study's config, 400 × 64, cpu-small, K uniform
# on 1..100; the run its ratios are to: the same budget)
VARIANTS = {
    "dpwm": ("DPWM (paper), the study's config: 400 × 64", None),
    "dpwm_b16": ("batch 16 × 2200 (4× the updates)", "dpwm"),
    "dpwm_residual": ("residual output", "dpwm"),
    "dpwm_gate": ("gated residual output", "dpwm"),
    "dpwm_hcode": ("horizon code (16)", "dpwm"),
    "dpwm_nodrop": ("no dropout", "dpwm"),
    "dpwm_mix": ("K mix (½ uniform, ½ log-uniform)", "dpwm"),
    "dpwm_warmup": ("100 warm-up steps", "dpwm"),
    "dpwm_b16_nodrop": ("b16 + no dropout", "dpwm"),
    "dpwm_b16_gate": ("b16 + no dropout + gated residual", "dpwm"),
    "dpwm_b16_gate_hcode": ("b16 + no dropout + gated residual + horizon code", "dpwm"),
    "dpwm_b16_gate_k200": ("b16 + no dropout + gated residual, K_max 200", "dpwm"),
    "dpwm_combo1": ("b16 + no dropout + residual + horizon code + K mix + warm-up", "dpwm"),
    "dpwm_5min": ("**DPWM (paper)**, 800 × 64: the recipe's budget", None),
    "dpwm_recipe1": ("first recipe: b16 × 1800 + no dropout + gated residual + horizon code, K_max 200", "dpwm_5min"),
    "dpwm_last": ("paper + last-token readout, 800 × 64", "dpwm_5min"),
    "dpwm_recipe_last": ("first recipe + last-token readout", "dpwm_5min"),
    "dpwm_recipe_last_mix": ("first recipe + last token + K mix", "dpwm_5min"),
    "dpwm_recipe_last_b8": ("first recipe + last token, b8 × 3600", "dpwm_5min"),
    "dpwm_causal": ("first recipe + last token + K mix + causal window", "dpwm_5min"),
    "dpwm_prefix8": ("… + 8 horizons per window (prefix_targets 8)", "dpwm_5min"),
    "dpwm_prefix8_b8": ("… + 8 horizons per window, b8 × 3600", "dpwm_5min"),
    "dpwm_prefix32": ("… + 32 horizons per window", "dpwm_5min"),
    "dpwm_recipe": ("**DPWM (cpu recipe)**: the 8-horizon line as the preset cpu-recipe and its training settings", "dpwm_5min"),
    "dpwm_paper_20min": ("**DPWM (paper)**, 3200 × 64: 20-min budget", None),
    "dpwm_recipe1_20min": ("first recipe, 7200 × 16: 20-min budget", "dpwm_paper_20min"),
    "dpwm_recipe_20min": ("**DPWM (cpu recipe)**, 7200 × 16: 20-min budget", "dpwm_paper_20min"),
}
BASELINES = {"one_step": "one-step MLP (study)", "adm3": "ADM_{K=3} (study)"}


# The study's number format and run loader (train time and batch from metrics.csv / config.toml).
_spec = importlib.util.spec_from_file_location("dmc_results", ROOT / "scripts" / "dmc-results.py")
_study = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_study)
num, load = _study.num, _study.load


def scores(r, field):
    s = {x["k"]: x for x in r["scores"]}
    return [s[k][field] for k in HORIZONS]


def main():
    md = ["# The CPU-scale DPWM ablation: generated tables", "",
          "Written by `scripts/ablation-results.py` from runs/dmc/ (`bash scripts/ablation-dmc.sh`).",
          "Held-out episodes, 128 windows per K (the study's). The ratio in parentheses is to the",
          "paper's DPWM at the same budget: the study's config (400 × 64) for each option alone in the",
          "first round, 800 × 64 for the recipes' 5 minutes, 3200 × 64 for 20. One-step and ADM_{K=3} are the study's runs",
          "(docs/results/dmc/, the same data and windows). `train s` is samples over the run's last",
          "rate in metrics.csv (for a resumed run, its last part's rate), with other work on the machine.",
          ""]
    for task in ["cheetah-run", "hopper-hop", "walker-run", "humanoid-walk"]:
        runs = {m: RUNS / task / "random" / m for m in VARIANTS}
        runs = {m: d for m, d in runs.items() if (d / "eval.json").exists()}
        if not runs:
            continue
        results = {m: load(d) for m, d in runs.items()}
        (OUT / task / "random" / "ablation").mkdir(parents=True, exist_ok=True)
        for m, r in results.items():
            (OUT / task / "random" / "ablation" / f"{m}.json").write_text(json.dumps(r, indent=1))
        base = {m: json.loads((OUT / task / "random" / f"{m}.json").read_text()) for m in BASELINES}
        first = next(iter(results.values()))
        for field, title in [("mse_raw", "raw MSE"), ("mse_normalized", "normalized MSE")]:
            md += [f"## {task}, random: {title}", "",
                   "| variant | " + " | ".join(f"K = {k}" for k in HORIZONS) + " | steps × batch | train s |",
                   "|---|" + "---:|" * (len(HORIZONS) + 2)]
            for m, r in results.items():
                v = scores(r, field)
                same = results.get(VARIANTS[m][1])
                cells = [num(x) + (f" ({x / b:.2f}×)" if same else "")
                         for x, b in zip(v, scores(same, field) if same else v)]
                md.append(f"| {VARIANTS[m][0]} | " + " | ".join(cells)
                          + f" | {r['train_steps']} × {r['train_batch']} | {r['train_seconds']:.0f} |")
            for m, title_b in BASELINES.items():
                r = base[m]
                md.append(f"| {title_b} | " + " | ".join(num(x) for x in scores(r, field))
                          + f" | {r['train_steps']} × {r['train_batch']} | {r['train_seconds']:.0f} |")
            for ref, name in [("copy_", "copy o_t"), ("mean_", "mean o")]:
                md.append(f"| {name} | " + " | ".join(num(x) for x in scores(first, ref + field)) + " | | |")
            md.append("")
        plot = [runs[m] for m in ["dpwm_5min", "dpwm_recipe", "dpwm_paper_20min", "dpwm_recipe_20min"] if m in runs]
        stem = IMG / f"dmc-ablation-{task}"
        subprocess.run([str(DPWM), "report", *map(str, plot), "--out", str(stem)], check=True,
                       stdout=subprocess.DEVNULL)
        stem.with_suffix(".md").unlink(missing_ok=True)
        md.append(f"![{task} random: DPWM variants](../../img/dmc-ablation-{task}.png)\n")
    (OUT / "ablation.md").write_text("\n".join(md))
    print(f"wrote {OUT / 'ablation.md'}", file=sys.stderr)


if __name__ == "__main__":
    main()
