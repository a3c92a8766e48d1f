"""The results tables of docs/results.md and docs/planning.md, built from the committed JSON.

Each generated table sits between `<!-- table NAME: written by scripts/results-tables.py -->` and
`<!-- end NAME -->`; this script rewrites what is between them. `--check` rewrites nothing and
fails, naming the tables, where the files differ from what the JSON gives (`make lint` runs it).
    python3 scripts/results-tables.py [--check]
"""

import json
import math
import pathlib
import re
import statistics
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
DMC = ROOT / "docs" / "results" / "dmc"
TASKS = {"cheetah-run": "cheetah", "humanoid-walk": "humanoid", "hopper-hop": "hopper", "walker-run": "walker"}
# Paper Tab. 1, random-action halves, raw MSE at K = 16 and 200 (None: N/A).
PAPER = {
    "cheetah-run": {"dpwm": (0.0920, 0.5110), "adm3": (1.8550, 1.7875), "mosim": (0.2331, 0.3190)},
    "humanoid-walk": {"dpwm": (0.9172, 3.2823), "adm3": (10.8206, 18.2562), "mosim": (3.0627, 5.2478)},
    "hopper-hop": {"dpwm": (0.4050, 0.5975), "adm3": (0.6727, 1.1014), "mosim": (0.1887, 0.5982)},
    "walker-run": {"dpwm": (1.7475, 1.6793), "adm3": (2.4299, 3.8563), "mosim": (1.7650, None)},
}


def fmt(v):
    """Three significant digits; integers from 100 up; powers of ten from 10^4 up."""
    if v is None:
        return "N/A"
    if abs(v) >= 1e4:
        return f"{v:.1e}".replace("e+0", "e").replace("e+", "e")
    if abs(v) >= 100:
        return f"{v:.0f}"
    return f"{v:#.3g}"


def result(path):
    return json.loads((DMC / path).read_text())


def mse(r, k, field="mse_raw"):
    s = next((s for s in r["scores"] if s["k"] == k), None)
    if s is None:
        raise SystemExit(f"results-tables.py: {r['model']} has no score at K = {k}")
    return None if s["non_finite"] > 0 else s[field]


def bold(cells, values):
    """`cells` with the smallest of `values` (None: not compared) in bold."""
    best = min((v for v in values if v is not None), default=None)
    return [f"**{c}**" if v is not None and v == best else c for c, v in zip(cells, values)]


def rows(head, align, body):
    return "\n".join([f"| {' | '.join(head)} |", "|" + "|".join(align) + "|", *(f"| {' | '.join(r)} |" for r in body)])


def tab1():
    """Raw MSE at K = 16 and 200, random train and eval, every model kind and the paper's."""
    models = ["dpwm", "one_step", "adm3", "adm100", "mosim"]
    head = ["task", "K", "DPWM_{K=100}", "one-step", "ADM_{K=3}", "ADM_{K=100}", "MoSim", "copy `o_t`",
            "paper DPWM", "paper ADM_{K=3}", "paper MoSim"]
    body = []
    for task, name in TASKS.items():
        rs = [result(f"{task}/random/{m}.json") for m in models]
        for i, k in enumerate([16, 200]):
            vals = [mse(r, k) for r in rs]
            paper = [PAPER[task][m][i] for m in ["dpwm", "adm3", "mosim"]]
            body.append([name, str(k), *bold(map(fmt, vals), vals), fmt(mse(rs[0], k, "copy_mse_raw")), *map(fmt, paper)])
    return rows(head, ["---", "---:"] + ["---:"] * 9, body)


def quad(vals, ks):
    return " / ".join(vals[k] for k in ks)


def kmax():
    """The K_max study's normalized MSE, in distribution and on random actions."""
    ks = [1, 16, 50, 100, 200]
    sets = {d: {m: result(f"cheetah-run/{d}/{m}.json") for m in ["dpwm_k50", "dpwm", "dpwm_k400"]}
            for d in ["kmax-intermix", "kmax-on-random"]}
    cells = {}
    for d, rs in sets.items():
        for k in ks:
            vals = [mse(r, k, "mse_normalized") for r in rs.values()]
            for m, c in zip(rs, bold([f"{v:.3f}" for v in vals], vals)):
                cells[d, m, k] = c
    body = [[str(n), *(" / ".join(cells[d, m, k] for k in ks) for d in sets)]
            for m, n in [("dpwm_k50", 50), ("dpwm", 100), ("dpwm_k400", 400)]]
    return rows(["K_max", "intermix eval", "random-action eval"], ["---:", "---", "---"], body)


def budget():
    """cheetah-run random at the study's budget and at 4× its steps."""
    ks = [1, 16, 100, 200]
    names = {"dpwm": "DPWM_{K=100}", "adm3": "ADM_{K=3}"}
    rs = {(m, b): result(f"cheetah-run/random/{m}{s}.json") for m in names for b, s in [("5", ""), ("20", "_20min")]}
    best = {k: min(mse(r, k) for r in rs.values()) for k in ks}
    cell = lambda r, k: f"**{fmt(mse(r, k))}**" if mse(r, k) == best[k] else fmt(mse(r, k))
    body = [[n, *(" / ".join(cell(rs[m, b], k) for k in ks) for b in ["5", "20"])] for m, n in names.items()]
    return rows(["model", "5 min", "20 min"], ["---", "---", "---"], body)


DATASETS = [("cheetah-run", "random", "cheetah random"), ("hopper-hop", "random", "hopper random"),
            ("walker-run", "random", "walker random"), ("humanoid-walk", "random", "humanoid random"),
            ("cheetah-run", "intermix", "cheetah intermix"), ("humanoid-walk", "intermix", "humanoid intermix")]


def recipe_study():
    """Raw MSE at K = 100 / 200 of the study rerun with the CPU recipe, every dataset."""
    models = ["dpwm_5min", "dpwm_recipe", "one_step", "adm3", "adm100", "mosim"]
    head = ["dataset", "DPWM (paper), 5 min", "DPWM (cpu recipe)", "one-step", "ADM_{K=3}", "ADM_{K=100}", "MoSim"]
    body = []
    for task, data, name in DATASETS:
        rs = [result(f"{task}/{data}/{m}.json") for m in models]
        per_k = [bold(map(fmt, v), v) for v in ([mse(r, k) for r in rs] for k in [100, 200])]
        body.append([name, *(f"{a} / {b}" for a, b in zip(*per_k))])
    return rows(head, ["---"] * 7, body)


def recipe():
    """The recipe against the paper's DPWM at the same ~5 minutes and the baselines, K = 1 / 16 / 100 / 200."""
    ks = [1, 16, 100, 200]
    models = ["dpwm_5min", "dpwm_recipe", "one_step", "adm3", "adm100"]
    head = ["dataset", "DPWM (paper), 800 × 64", "DPWM (cpu recipe)", "recipe / paper", "one-step", "ADM_{K=3}",
            "ADM_{K=100}", "copy `o_t`"]
    body = []
    for task in ["cheetah-run", "hopper-hop", "walker-run", "humanoid-walk"]:
        rs = {m: result(f"{task}/random/{m}.json") for m in models}
        cells = {m: [] for m in models}
        for k in ks:
            vals = [mse(r, k) for r in rs.values()]
            for m, c in zip(rs, bold(map(fmt, vals), vals)):
                cells[m].append(c)
        ratio = " / ".join(f"{mse(rs['dpwm_recipe'], k) / mse(rs['dpwm_5min'], k):.2f}" for k in ks)
        copy = " / ".join(fmt(mse(rs["dpwm_recipe"], k, "copy_mse_raw")) for k in ks)
        c = {m: " / ".join(v) for m, v in cells.items()}
        body.append([task, c["dpwm_5min"], c["dpwm_recipe"], ratio, c["one_step"], c["adm3"], c["adm100"], copy])
    return rows(head, ["---"] * 8, body)


def ablation_ratio(task, variant, base, k):
    path = f"{task}/random/ablation/{{}}.json"
    return mse(result(path.format(variant)), k) / mse(result(path.format(base)), k)


ALONE = [("dpwm_b16", "batch 16 × 2200 (4× the updates, same samples)"), ("dpwm_residual", "residual output"),
         ("dpwm_gate", "gated residual output"), ("dpwm_hcode", "horizon code (16)"), ("dpwm_nodrop", "no dropout"),
         ("dpwm_mix", "K mix"), ("dpwm_warmup", "100 warm-up steps")]


def ablation_alone():
    """Each option alone on the paper's DPWM, raw MSE as a ratio to it (the study's 400 × 64),
    K = 1 / 16 / 100 / 200; the best of each task and K in bold."""
    tasks, ks = ["cheetah-run", "hopper-hop"], [1, 16, 100, 200]
    ratio = {(t, v, k): ablation_ratio(t, v, "dpwm", k) for t in tasks for v, _ in ALONE for k in ks}
    best = {(t, k): min(ratio[t, v, k] for v, _ in ALONE) for t in tasks for k in ks}
    cell = lambda t, v, k: f"**{ratio[t, v, k]:.2f}**" if ratio[t, v, k] == best[t, k] else f"{ratio[t, v, k]:.2f}"
    body = [[label, *(" / ".join(cell(t, v, k) for k in ks) for t in tasks)] for v, label in ALONE]
    return rows(["option alone", *tasks], ["---"] * 3, body)


SECOND = [("dpwm_recipe1", "first recipe (b16 × 1800, no dropout, gated residual, horizon code, K ≤ 200)"),
          ("dpwm_recipe_last", "+ last-token readout"), ("dpwm_recipe_last_mix", "+ K mix"),
          ("dpwm_causal", "+ causal window"), ("dpwm_recipe", "+ 8 horizons per window (**the CPU recipe**)"),
          ("dpwm_prefix32", "the same, 32 horizons per window (16–31 % more time)")]


def ablation_second():
    """The second round, each line adding to the one above, as ratios to the paper's DPWM at the
    recipe's ~5 minutes (800 × 64); the recipe's line in bold."""
    tasks, ks = ["cheetah-run", "hopper-hop"], [1, 16, 100, 200]
    body = []
    for v, label in SECOND:
        cells = [" / ".join(f"{ablation_ratio(t, v, 'dpwm_5min', k):.2f}" for k in ks) for t in tasks]
        body.append([label, *(f"**{c}**" if v == "dpwm_recipe" else c for c in cells)])
    return rows(["variant (each adds to the line above, from the first recipe)", *tasks], ["---"] * 3, body)


def recipe_val():
    """The second round again (seed 0 of `seeds-dmc.sh`), scored on the validation episodes: raw MSE
    as a ratio to the paper's DPWM at the same ~5 minutes, K = 1 / 16 / 100 / 200, and the choice
    these episodes make: the lowest geometric mean of the eight ratios among the variants that cost
    the same time (all but the 32-horizon one)."""
    tasks, ks = ["cheetah-run", "hopper-hop"], [1, 16, 100, 200]
    path = lambda t, m: DMC / "seeds" / t / "random" / f"{m}-seed0.val.json"
    variants = [(v, label) for v, label in SECOND if all(path(t, v).exists() for t in tasks)]
    if not all(path(t, "dpwm_5min").exists() for t in tasks) or len(variants) < len(SECOND):
        return "(the validation runs of the second round have not all finished yet)"
    val = lambda t, m: json.loads(path(t, m).read_text())
    ratio = {(v, t, k): mse(val(t, v), k) / mse(val(t, "dpwm_5min"), k) for v, _ in variants for t in tasks for k in ks}
    score = {v: math.exp(statistics.mean(math.log(ratio[v, t, k]) for t in tasks for k in ks))
             for v, _ in variants if v != "dpwm_prefix32"}
    pick = min(score, key=score.get)
    body = []
    for v, label in variants:
        cells = [" / ".join(f"{ratio[v, t, k]:.2f}" for k in ks) for t in tasks]
        mean = f"{score[v]:.2f}" if v in score else "(more time)"
        body.append([label.replace("**", ""), *(f"**{c}**" if v == pick else c for c in cells), mean])
    head = ["variant (validation episodes)", *tasks, "geometric mean"]
    return rows(head, ["---", "---", "---", "---:"], body)


SEED_MODELS = {"dpwm_5min": "DPWM (paper)", "dpwm_recipe": "DPWM (cpu recipe)", "one_step": "one-step",
               "adm3": "ADM_{K=3}", "adm100": "ADM_{K=100}"}


def seed_runs(task, data, split):
    """The runs of every model with all three seeds on one dataset, scored on the held-out
    episodes (`split = ""`) or the validation ones (`".val"`)."""
    found = {m: [DMC / "seeds" / task / data / f"{m}-seed{i}{split}.json" for i in range(3)] for m in SEED_MODELS}
    rs = {m: [json.loads(p.read_text()) for p in f] for m, f in found.items() if all(p.exists() for p in f)}
    hashes = {r["dataset_hash"] for runs in rs.values() for r in runs}
    if len(hashes) > 1:
        raise SystemExit(f"results-tables.py: the seeds of {task}/{data} were scored on {len(hashes)} "
                         "different datasets (dataset_hash); rerun them on one collection")
    return rs


def seed_winner(rs, k):
    """Each model's seeds' raw MSE at K (a diverged one: inf), and the winner beyond the spread:
    the lowest mean with every seed below every seed of every other model, else None."""
    v = {m: [math.inf if x is None else x for x in (mse(r, k) for r in runs)] for m, runs in rs.items()}
    mean = {m: statistics.mean(x) for m, x in v.items()}
    best = min(mean, key=mean.get)
    beyond = max(v[best]) < min(min(x) for m, x in v.items() if m != best)
    return v, mean, best, beyond


def seeds():
    """Three training seeds per model: mean ± sd of the raw MSE on the held-out episodes, and the
    model that wins beyond the seeds' spread (`seed_winner`: a seed whose rollout diverges cannot
    hide behind a huge sd), among the models whose three seeds have all finished ("–": not yet)."""
    body = []
    for task, data, name in DATASETS:
        rs = seed_runs(task, data, "")
        if len(rs) < 2:
            continue
        for k in [16, 100, 200]:
            v, mean, best, beyond = seed_winner(rs, k)
            win = SEED_MODELS[best] if beyond else f"none ({SEED_MODELS[best]} ahead within the spread)"
            def cell(m):
                if m not in v:
                    return "–"
                if math.inf in v[m]:
                    return "N/A"
                return f"{fmt(mean[m])} ± {statistics.stdev(v[m]):.2g}"
            body.append([name, str(k), *(cell(m) for m in SEED_MODELS), win])
    if not body:
        return "(no dataset has all three seeds of two models yet)"
    align = ["---", "---:", *["---:"] * len(SEED_MODELS), "---"]
    return rows(["dataset", "K", *SEED_MODELS.values(), "wins beyond the seed spread"], align, body)


def seeds_val():
    """The same runs on the validation episodes: the leader (lowest mean) and whether it wins
    beyond the spread, beside the held-out one; the cells where the two splits name one leader."""
    body, same = [], 0
    for task, data, name in DATASETS:
        held, val = seed_runs(task, data, ""), seed_runs(task, data, ".val")
        models = sorted(set(held) & set(val), key=list(SEED_MODELS).index)
        if len(models) < 2:
            continue
        for k in [16, 100, 200]:
            cells = []
            for rs in ({m: held[m] for m in models}, {m: val[m] for m in models}):
                _, mean, best, beyond = seed_winner(rs, k)
                cells.append((best, f"{SEED_MODELS[best]} {fmt(mean[best])}" + (" (beyond the spread)" if beyond else "")))
            same += cells[0][0] == cells[1][0]
            body.append([name, str(k), cells[0][1], cells[1][1], "yes" if cells[0][0] == cells[1][0] else "no"])
    if not body:
        return "(no dataset has all three seeds of two models yet)"
    body.append(["", "", "", "", f"{same} of {len(body)}"])
    return rows(["dataset", "K", "held-out leader (mean)", "validation leader (mean)", "same"],
                ["---", "---:", "---", "---", "---"], body)


# The ball-head candidates (issue 42): file stem in docs/results/pong/ball/, the row's label.
PONG_BALL = [
    ("shipped", "shipped (2026-12-20): two frames, skip 3"),
    ("ball-w1", "+ ball head, λ = 1, 6000 steps (`dpwm-ball-w1.toml`)"),
    ("ball-w4", "+ ball head, λ = 4, 6000 steps (`dpwm-ball-w4.toml`)"),
    ("ball-w1-then-w1", "λ = 1, + 6000 steps (`dpwm-ball-w1-then-w1.toml`)"),
    ("ball-w4-then-w4", "λ = 4, + 6000 steps (`dpwm-ball-w4-then-w4.toml`)"),
    ("track-w1", "a new head reading the ball's course, λ = 1, 5000 steps from the λ = 1 row above (`dpwm-track-w1.toml`)"),
    ("track-w4", "a new head reading the ball's course, λ = 4, 5000 steps from the λ = 1 row above (`dpwm-track-w4.toml`)"),
    ("track-w1-more", "the course's λ = 1 row (shipped), + 5000 steps as it is (`dpwm-track-w1-more.toml`)"),
    ("bounce-w1", "the course's λ = 1 row (shipped), its line also turned at the paddles' faces, + 5000 steps (`dpwm-bounce-w1.toml`)"),
    ("bounce-w1-sharp30", "the turned line's row drawing its ball whole from presence 0.3 on (`model.ball_sharp = 0.3`, the same weights)"),
    ("bounce-w1-then-w1", "the turned line's row, + 5000 steps, λ = 1 (`dpwm-bounce-w1-then-w1.toml`)"),
    ("bounce-w1-then-w2", "the turned line's row, + 5000 steps, λ = 2 (`dpwm-bounce-w1-then-w2.toml`)"),
    ("bounce-more", "the λ = 2 row (shipped), + 5000 steps as it is (`dpwm-bounce-more.toml`)"),
    ("serve", "the λ = 2 row (shipped), its line served from the centre, + 5000 steps (`dpwm-serve.toml`)"),
    ("serve-more", "the served row, + 5000 steps as it is (`dpwm-serve-more.toml`)"),
    ("serve-mirror", "the served row, + 5000 steps, serves scored against their nearest mirror image (`dpwm-serve-mirror.toml`)"),
]


def pong_ball(split):
    """The ball-head candidates on Pong's validation (`split = ".val"`) or held-out episodes."""
    body = []
    for stem, label in PONG_BALL:
        path = ROOT / "docs" / "results" / "pong" / "ball" / f"{stem}{split}.json"
        if not path.exists():
            continue
        r = json.loads(path.read_text())
        at = {s["k"]: s for s in r["scores"]}
        ball = " / ".join(f"{100 * at[k]['objects']['model']['ball_found']:.0f} %" for k in (1, 2, 4, 16, 100))
        pixels = " / ".join(f"{at[k]['mse_raw'] * 1e4:.2f}" for k in sorted(at))
        agent = max(at[k]["objects"]["model"]["agent_dy_median"] for k in at)
        opponent = max(at[k]["objects"]["model"]["opponent_dy_median"] for k in at if k <= 16)
        body.append([label, str(r["train_steps"]), ball, pixels, f"{agent:.1f}", f"{opponent:.1f}"])
    ks = " / ".join(str(s["k"]) for s in r["scores"])
    head = ["model", "steps in all", "ball within 4 px, K = 1 / 2 / 4 / 16 / 100", f"pixel MSE ×1e-4, K = {ks}",
            "agent \\|Δy\\| median, worst K", "opponent \\|Δy\\| median, worst K ≤ 16"]
    return rows(head, ["---", "---:", "---:", "---:", "---:", "---:"], body)


# The demo's models, by the commit that shipped each (scripts/pong-shipped.sh scores them).
PONG_SHIPPED = [
    ("809aaf3", "2026-12-13", "cpu-small, one frame, K_max 100"),
    ("0927d0a", "2026-12-16", "CPU recipe, K_max 400, step 9000"),
    ("71be1aa", "2026-12-16", "CPU recipe, step 9750 annealed"),
    ("f3cd504", "2026-12-19", "two frames"),
    ("5510402", "2026-12-20", "two frames, skip path"),
    ("737ee1b", "2026-12-20", "skip path, 6000 steps more"),
    ("3096554", "2026-12-21", "ball head, λ = 1"),
    ("e219090", "2026-12-21", "ball head reading the ball's course"),
    ("77d989c", "2026-12-21", "the course's line turned at the paddles, λ = 2"),
]
# Paper Tab. 5, DPWM_{K=100}, pixel MSE at the K it reports.
PAPER_PONG = {1: 1.18e-4, 16: 5.55e-4, 100: 5.94e-4, 200: 5.59e-4, 400: 5.98e-4}


def pong_shipped():
    """Every shipped demo model on the held-out episodes, with the references and the paper's Tab. 5."""
    body, ks, last = [], None, None
    for commit, date, label in PONG_SHIPPED:
        path = ROOT / "docs" / "results" / "pong" / "shipped" / f"{commit}.json"
        if not path.exists():
            continue
        last = json.loads(path.read_text())
        at = {s["k"]: s for s in last["scores"]}
        ks = sorted(at)
        objects = lambda k: at[k]["objects"]["model"]
        body.append([f"{date} (`{commit}`)", label, str(last["train_steps"]),
                     " / ".join(f"{at[k]['mse_raw'] * 1e4:.2f}" for k in ks),
                     f"{max(objects(k)['agent_dy_median'] for k in ks):.1f}",
                     f"{max(objects(k)['opponent_dy_median'] for k in ks if k <= 16):.1f}",
                     " / ".join(f"{100 * objects(k)['ball_found']:.0f} %" for k in ks if k <= 100)])
    if last is None:
        return rows(["model"], ["---"], [["(no model scored yet: bash scripts/pong-shipped.sh)"]])
    at = {s["k"]: s for s in last["scores"]}
    for name, field in [("copy `o_t`", "copy"), ("mean training frame", "mean")]:
        o = lambda k: at[k]["objects"][field]
        body.append(["reference", name, "",
                     " / ".join(f"{at[k][f'{field}_mse_raw'] * 1e4:.2f}" for k in ks),
                     f"{max(o(k)['agent_dy_median'] for k in ks):.1f}",
                     f"{max(o(k)['opponent_dy_median'] for k in ks if k <= 16):.1f}",
                     " / ".join(f"{100 * o(k)['ball_found']:.0f} %" for k in ks if k <= 100)])
    body.append(["paper Tab. 5", "DPWM_{K=100}, its own data", "",
                 " / ".join(f"{PAPER_PONG[k] * 1e4:.2f}" if k in PAPER_PONG else "–" for k in ks), "", "", ""])
    head = ["shipped", "model", "steps in all", "pixel MSE ×1e-4, K = " + " / ".join(map(str, ks)),
            "agent \\|Δy\\| median, worst K", "opponent, worst K ≤ 16",
            "ball within 4 px, K = " + " / ".join(str(k) for k in ks if k <= 100)]
    return rows(head, ["---", "---", "---:", "---:", "---:", "---:", "---:"], body)


# `dpwm play` runs (docs/results/pong/play/): the model's stem and label; each file is
# `{stem}-{script}.json`, or `{stem}-{script}-every{N}.json` re-anchored every N steps (else 64),
# or `{stem}-{script}-early16.json` with the page's play rule since the twelfth session.
PONG_PLAY = [("shipped", "before (2026-12-20)"), ("ball", "ball head (2026-12-21)"),
             ("track", "ball's course (shipped 2026-12-21, evening)"),
             ("bounce", "the line turned at the paddles, λ = 2 (shipped 2026-12-21, night)"),
             ("bounce-more", "the same, + 5000 steps (sixth round's control)"),
             ("serve", "the same, served from the centre, + 5000 steps (sixth round)"),
             ("serve-more", "served, + 5000 steps more (the mirror's control)"),
             ("serve-mirror", "served, + 5000 steps, serves against their nearest mirror image")]


def play_rule(r):
    """A play.json's re-anchoring rule and way of drawing the ball, as the tables write it."""
    rule = r.get("rule", {"every": r.get("every"), "early": 0})
    text = f"every {rule['every']}" + (f", early after {rule['early']}" if rule["early"] else "")
    text += f", on its frames snapped at w > {rule['snap']:g}" if rule.get("snap") else ""
    return text + (f", ball whole at p ≥ {r['ball_sharp']:g}" if r.get("ball_sharp") else "")


def play_streaks(r):
    """Longest moving streak (median / largest / starts ≥ 100) and longest flat one (median / largest)."""
    if "longest_flat" not in r:
        return ["–", "–"]
    med = lambda v: sorted(v)[len(v) // 2]
    m, f = r["longest_moving"], r["longest_flat"]
    return [f"{med(m)} / {max(m)} / {sum(n >= 100 for n in m)}", f"{med(f)} / {max(f)}"]


def play_steps(r, key="over_steps"):
    """Over every step: both paddles · ball · ball moving as Pong's, and the opponent with /
    without the ball drawn (the ball as Pong's only where the run counted it)."""
    if key not in r:
        return "–"
    o = r[key]
    pong = f"{100 * o['ball_as_pong']:.0f}" if "ball_as_pong" in o else "–"
    return (f"{100 * o['both_paddles']:.0f} · {100 * o['ball']:.0f} · {pong} % · "
            f"{100 * o['opponent_with_ball']:.0f} / {100 * o['opponent_without_ball']:.0f} %")


PLAY_HEAD = ["most steps moving: median / largest / starts ≥ 100", "flat: median / largest",
             "every step: both paddles · ball · ball moving as Pong's · opponent with / without ball"]


def pong_play(split=""):
    """`dpwm play` of the shipped models, held-out starts (`split = ""`) or validation ones (".val")."""
    body, r = [], None
    for stem, label in PONG_PLAY:
        for script in ("recorded", "up-down", "up", "chase"):
            for suffix in ("", "-every32", "-every16", "-every8", "-every4", "-early16"):
                path = ROOT / "docs" / "results" / "pong" / "play" / f"{stem}-{script}{suffix}{split}.json"
                if not path.exists():
                    continue
                r = json.loads(path.read_text())
                cell = lambda f: f"{100 * f['both_paddles']:.0f} · {100 * f['ball']:.0f} · {100 * f['ball_moving']:.0f} %"
                body.append([label, f"`{script}`", play_rule(r), *(cell(f) for f in r["at"]), *play_streaks(r),
                             play_steps(r)])
    head = ["model", "script", "re-anchored", *(f"t = {f['t']}: both paddles · ball · ball moving" for f in r["at"]), *PLAY_HEAD]
    return rows(head, ["---", "---", "---", *["---:"] * (len(r["at"]) + 3)], body)


def pong_play_rules():
    """The play rules tried on the validation starts with the chasing player (`scripts/pong-play-rules.sh`)."""
    body, r = [], None
    for path in sorted((ROOT / "docs" / "results" / "pong" / "play" / "rules").glob("*.val.json"),
                       key=lambda p: [int(x) if x.isdigit() else x for x in re.split(r"(\d+)", p.name)]):
        r = json.loads(path.read_text())
        cell = lambda f: f"{100 * f['both_paddles']:.0f} · {100 * f['ball_moving']:.0f} %"
        body.append([play_rule(r), *(cell(f) for f in r["at"]), *play_streaks(r), play_steps(r)])
    body.append(["true Pong: the recorded episodes' own frames at those steps", *["–"] * (len(r["at"]) + 2),
                 play_steps(r, "recorded_over_steps")])
    head = ["re-anchored (chase, validation starts)", *(f"t = {f['t']}: both paddles · ball moving" for f in r["at"]), *PLAY_HEAD]
    return rows(head, ["---", *["---:"] * (len(r["at"]) + 3)], body)


def planning():
    """docs/results/planning/cheetah-run/report.md's table (`dpwm plan-report`)."""
    text = (ROOT / "docs" / "results" / "planning" / "cheetah-run" / "report.md").read_text()
    return "\n".join(l for l in text.splitlines() if l.startswith("|"))


TABLES = {
    "docs/results.md": {"dmc-tab1": tab1, "dmc-kmax": kmax, "dmc-budget": budget, "dmc-recipe-study": recipe_study,
                        "dmc-recipe": recipe, "dmc-recipe-val": recipe_val, "dmc-seeds": seeds, "dmc-seeds-val": seeds_val, "dmc-ablation-alone": ablation_alone,
                        "dmc-ablation-second": ablation_second, "pong-shipped": pong_shipped,
                        "pong-ball-val": lambda: pong_ball(".val"),
                        "pong-ball": lambda: pong_ball(""), "pong-play": pong_play,
                        "pong-play-val": lambda: pong_play(".val"), "pong-play-rules": pong_play_rules},
    "docs/planning.md": {"planning-cheetah-run": planning},
}


def main(check):
    stale = []
    for doc, tables in TABLES.items():
        path = ROOT / doc
        text = path.read_text()
        for name, build in tables.items():
            start = f"<!-- table {name}: written by scripts/results-tables.py -->\n"
            pattern = re.compile(re.escape(start) + r"(.*?)" + re.escape(f"<!-- end {name} -->"), re.S)
            found = pattern.findall(text)
            if len(found) != 1:
                raise SystemExit(f"results-tables.py: {doc} has {len(found)} blocks of table {name} (1 expected)")
            new = build() + "\n"
            if found[0] != new:
                stale.append(f"{doc}: {name}")
                text = pattern.sub(lambda _: start + new + f"<!-- end {name} -->", text)
        if not check:
            tmp = path.with_suffix(".md.tmp")
            tmp.write_text(text)
            tmp.replace(path)
    if check and stale:
        raise SystemExit("results-tables.py: tables that differ from the committed JSON (run "
                         "`python3 scripts/results-tables.py`): " + ", ".join(stale))
    print(("checked " if check else "wrote ") + ", ".join(f"{d} ({len(t)} tables)" for d, t in TABLES.items())
          + (f"; rewrote {', '.join(stale)}" if stale and not check else ""))


if __name__ == "__main__":
    main("--check" in sys.argv[1:])
