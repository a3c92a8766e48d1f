"""Tables and plots of the DMC reproduction (scripts/repro-dmc.sh) for docs/results.md.

Reads runs/dmc/<task>/<data>/<model>/{eval.json,metrics.csv,config.toml}, copies each eval.json
(with the run's training time and budget added) to docs/results/dmc/, draws one plot per dataset
and the K_max study with `dpwm report`, and writes docs/results/dmc/tables.md: Tab. 1 (raw MSE)
and Tab. 2 (normalized MSE) layouts, our figures next to the paper's. A model without a run here
keeps its committed JSON (an earlier run of the same config), and the table says which those are.
"""

import csv
import json
import pathlib
import shutil
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parent.parent
RUNS = ROOT / "runs" / "dmc"
OUT = ROOT / "docs" / "results" / "dmc"
IMG = ROOT / "docs" / "img"
DPWM = ROOT / "target" / "release" / "dpwm"
TASKS = ["cheetah-run", "humanoid-walk", "hopper-hop", "walker-run"]
HORIZONS = [1, 16, 100, 200]
MODELS = ["dpwm", "dpwm_5min", "dpwm_recipe", "one_step", "adm3", "adm100", "mosim"]
TITLES = {"dpwm": "DPWM_{K=100} (paper)", "dpwm_5min": "DPWM (paper), 5 min", "dpwm_recipe": "DPWM (cpu recipe)", "one_step": "one-step MLP", "adm3": "ADM_{K=3}",
          "adm100": "ADM_{K=100}", "mosim": "MoSim", "dpwm_k50": "DPWM_{K=50}",
          "dpwm_k400": "DPWM_{K=400}", "dpwm_20min": "DPWM_{K=100}, 4× budget",
          "adm3_20min": "ADM_{K=3}, 4× budget"}
# Paper Tab. 1, raw MSE at K = 1, 16, 100, 200 (None: N/A); (random, policy) halves.
PAPER_TAB1 = {
    "cheetah-run": {"dpwm": ([0.0277, 0.0920, 0.1854, 0.5110], [0.1888, 0.2918, 0.4452, 1.3840]),
                    "adm3": ([0.0345, 1.8550, 1.7240, 1.7875], [0.2624, 17.3993, 25.6086, 34.0766]),
                    "mosim": ([0.0519, 0.2331, 0.3215, 0.3190], [0.2801, 1.8238, 11.0004, None])},
    "humanoid-walk": {"dpwm": ([0.2449, 0.9172, 2.6677, 3.2823], [0.2812, 1.9022, 5.7811, 7.7810]),
                      "adm3": ([0.2724, 10.8206, 17.9088, 18.2562], [0.3910, 28.5179, 49.4643, 51.0466]),
                      "mosim": ([0.3378, 3.0627, 4.5153, 5.2478], [0.6887, 9.2534, 17.4877, 20.4348])},
    "hopper-hop": {"dpwm": ([0.3727, 0.4050, 0.4081, 0.5975], [0.0820, 0.1249, 0.2733, 2.7208]),
                   "adm3": ([0.4960, 0.6727, 1.0853, 1.1014], [0.0253, 5.4239, 14.9331, 15.3578]),
                   "mosim": ([0.0105, 0.1887, 0.4158, 0.5982], [0.0452, 0.5634, 30.2598, None])},
    "walker-run": {"dpwm": ([0.0622, 1.7475, 1.1604, 1.6793], [0.1907, 2.0393, 3.7131, 18.9293]),
                   "adm3": ([0.0780, 2.4299, 3.8802, 3.8563], [0.1180, 14.9711, 55.7769, 44.1142]),
                   "mosim": ([0.0686, 1.7650, 15.3791, None], [0.3475, 11.9352, 33.7685, None])},
}
# Paper Tab. 2 (humanoid-walk, policy train / policy eval, normalized MSE).
PAPER_TAB2 = {"dpwm": [0.2700, 0.2394, 0.2658, 0.3234], "adm100": [0.3448, 0.2577, 0.2999, 0.3483],
              "adm3": [0.1385, 0.4318, 0.7756, 0.8882]}


def num(v):
    if v is None:
        return "N/A"
    return f"{v:.3e}" if v != 0 and not 1e-2 <= abs(v) < 1e4 else f"{v:.4f}"


def source(run, saved):
    """A run directory for `load` and `dpwm report`: `run` itself, else a temporary one holding
    the committed JSON `saved` as its eval.json (None if neither exists)."""
    if (run / "eval.json").exists():
        return run
    if not saved.exists():
        return None
    tmp = pathlib.Path(tempfile.mkdtemp()) / run.name
    tmp.mkdir()
    shutil.copyfile(saved, tmp / "eval.json")
    return tmp


def committed(task, data, m):
    return source(RUNS / task / data / m, OUT / task / data / f"{m}.json")


def load(run):
    if not (run / "metrics.csv").exists():  # a committed result (see `committed`)
        r = json.loads((run / "eval.json").read_text())
        r["earlier_run"] = True
        return r
    r = json.loads((run / "eval.json").read_text())
    rows = list(csv.DictReader((run / "metrics.csv").open()))
    cfg = (run / "config.toml").read_text()
    batch = int(next(l for l in cfg.splitlines() if l.startswith("batch")).split("=")[1])
    r["train_seconds"] = len(rows) * batch / float(rows[-1]["samples_per_s"])
    r["train_batch"] = batch
    return r


def score(r, k, field):
    s = next((s for s in r["scores"] if s["k"] == k), None)
    if s is None or s["non_finite"] > 0:
        return None  # the paper's N/A: a rollout that left the floats
    return s[field]


def table(results, field, paper, title):
    names = [m for m in results]
    head = "| K | " + " | ".join(f"{TITLES[m]}" for m in names)
    head += " | copy o_t | mean o |" + ("".join(f" paper {TITLES[m]} |" for m in paper) if paper else "")
    lines = [title, "", head, "|---:|" + "---:|" * (len(names) + 2 + len(paper or {}))]
    first = next(iter(results.values()))
    for i, k in enumerate(HORIZONS):
        vals = [score(results[m], k, field) for m in names]
        best = min((v for v in vals if v is not None), default=None)
        cells = [("**" + num(v) + "**") if v is not None and v == best else num(v) for v in vals]
        ref = field.replace("mse", "copy_mse"), field.replace("mse", "mean_mse")
        cells += [num(score(first, k, f)) for f in ref]
        cells += [num(p[i]) for p in (paper or {}).values()]
        lines.append(f"| {k} | " + " | ".join(cells) + " |")
    budget = ", ".join(f"{TITLES[m]} {r['train_steps']}×{r['train_batch']} in {r['train_seconds']:.0f} s"
                       + (" (earlier run)" if r.get("earlier_run") else "")
                       for m, r in results.items())
    return "\n".join(lines) + f"\n\nTraining: {budget}.\n"


def report(runs, stem):
    """The plot of `dpwm report` (its Markdown table is not kept: tables.md has the layouts)."""
    with tempfile.TemporaryDirectory() as tmp:
        out = pathlib.Path(tmp) / "report"
        cmd = [str(DPWM), "report", *map(str, runs), "--out", str(out)]
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        for ext in ["png", "svg"]:
            shutil.copyfile(out.with_suffix(f".{ext}"), stem.with_suffix(f".{ext}"))


def main():
    OUT.mkdir(parents=True, exist_ok=True)
    md = ["# DMC reproduction: generated tables", "",
          "Written by `scripts/dmc-results.py` from runs/dmc/ (`bash scripts/repro-dmc.sh`).", ""]
    for data, half in [("random", 0), ("intermix", 1)]:
        for task in TASKS:
            runs = {m: committed(task, data, m) for m in MODELS}
            runs = {m: d for m, d in runs.items() if d is not None}
            if not runs:
                continue
            results = {m: load(d) for m, d in runs.items()}
            for m, r in results.items():
                dest = OUT / task / data / f"{m}.json"
                dest.parent.mkdir(parents=True, exist_ok=True)
                if not r.get("earlier_run"):
                    dest.write_text(json.dumps(r, indent=1))
            paper = {m: v[half] for m, v in PAPER_TAB1.get(task, {}).items()}
            md.append(table(results, "mse_raw", paper,
                            f"## {task}, {data} train / {data} eval: raw MSE (Tab. 1 layout)"))
            tab2 = {m: results[m] for m in ["dpwm", "dpwm_5min", "dpwm_recipe", "adm100", "adm3"] if m in results}
            p2 = PAPER_TAB2 if task == "humanoid-walk" and data == "intermix" else None
            if tab2:
                md.append(table(tab2, "mse_normalized", p2,
                                f"### {task}, {data}: normalized MSE (Tab. 2 layout)"))
            report(list(runs.values()), IMG / f"dmc-{task}-{data}")
            md.append(f"![{task} {data}](../../img/dmc-{task}-{data}.png)\n")
    budget = {m: committed("cheetah-run", "random", m) for m in ["dpwm", "dpwm_20min", "adm3", "adm3_20min"]}
    if all(d is not None for d in budget.values()):
        results = {m: load(d) for m, d in budget.items()}
        for m in ["dpwm_20min", "adm3_20min"]:
            if not results[m].get("earlier_run"):
                (OUT / "cheetah-run" / "random" / f"{m}.json").write_text(json.dumps(results[m], indent=1))
        md.append(table(results, "mse_raw", None,
                        "## cheetah-run, random: the study's budget and 4× (raw MSE)"))
    study = [RUNS / "cheetah-run" / "intermix" / m for m in ["dpwm_k50", "dpwm", "dpwm_k400"]]
    ood = [RUNS / "cheetah-run" / "intermix-on-random" / m for m in ["dpwm_k50", "dpwm", "dpwm_k400"]]
    study = [source(d, OUT / "cheetah-run" / "kmax-intermix" / f"{d.name}.json") for d in study]
    ood = [source(d, OUT / "cheetah-run" / "kmax-on-random" / f"{d.name}.json") for d in ood]
    if all(d is not None for d in study + ood):
        report(study, IMG / "dmc-kmax-intermix")
        report(ood, IMG / "dmc-kmax-on-random")
        for name, dirs in [("intermix", study), ("on-random", ood)]:
            for d in dirs:
                dest = OUT / "cheetah-run" / f"kmax-{name}" / f"{d.name}.json"
                dest.parent.mkdir(parents=True, exist_ok=True)
                if dest.resolve() != (d / "eval.json").resolve():
                    dest.write_text((d / "eval.json").read_text())
        for title, dirs in [("in distribution (intermix eval)", study), ("on random actions", ood)]:
            rs = [json.loads((d / "eval.json").read_text()) for d in dirs]
            ks = [s["k"] for s in rs[0]["scores"]]
            md += [f"## K_max study, cheetah-run intermix train, {title}: normalized MSE", "",
                   "| K | " + " | ".join(TITLES[d.name] for d in dirs) + " |",
                   "|---:|" + "---:|" * len(dirs)]
            for k in ks:
                vals = [score(r, k, "mse_normalized") for r in rs]
                md.append(f"| {k} | " + " | ".join(num(v) for v in vals) + " |")
            md.append("")
        md += ["![K_max study, intermix](../../img/dmc-kmax-intermix.png)",
               "![K_max study, on random actions](../../img/dmc-kmax-on-random.png)", ""]
    (OUT / "tables.md").write_text("\n".join(md))
    print(f"wrote {OUT / 'tables.md'}", file=sys.stderr)


if __name__ == "__main__":
    main()
