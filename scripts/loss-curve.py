"""Training loss against step for runs' metrics.csv files, as an SVG (no plotting library needed):
the median of each block of steps, on a log scale.

    python3 scripts/loss-curve.py OUT.svg BLOCK LABEL=PATH/metrics.csv [LABEL=PATH ...]

A run continued by another (`train.init`) is `LABEL=FIRST.csv+SECOND.csv`: the second's steps
count on from the first's last.
"""
import csv
import math
import statistics
import sys


def blocks(paths, size):
    rows, offset = [], 0
    for path in paths.split("+"):
        part = list(csv.DictReader(open(path)))
        rows += [{**r, "step": int(r["step"]) + offset} for r in part]
        offset = rows[-1]["step"]
    out = []
    for a in range(0, len(rows), size):
        chunk = rows[a:a + size]
        if len(chunk) == size:
            out.append((int(chunk[-1]["step"]), statistics.median(float(r["loss"]) for r in chunk)))
    return out


def main():
    out, size, runs = sys.argv[1], int(sys.argv[2]), [a.split("=", 1) for a in sys.argv[3:]]
    series = [(label, blocks(path, size)) for label, path in runs]
    points = [p for _, s in series for p in s]
    x0, x1 = 0, max(x for x, _ in points)
    y0, y1 = math.log10(min(y for _, y in points)), math.log10(max(y for _, y in points))
    w, h, m = 760, 440, 84
    X = lambda x: m + (w - 2 * m) * (x - x0) / (x1 - x0)
    Y = lambda y: h - m - (h - 2 * m) * (math.log10(y) - y0) / (y1 - y0)
    colours = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd"]
    svg = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="DejaVu Sans" font-size="12">',
           f'<rect width="{w}" height="{h}" fill="white"/>',
           f'<line x1="{m}" y1="{h - m}" x2="{w - m}" y2="{h - m}" stroke="black"/>',
           f'<line x1="{m}" y1="{m}" x2="{m}" y2="{h - m}" stroke="black"/>',
           f'<text x="{w / 2}" y="{h - 20}" text-anchor="middle">optimizer step</text>',
           f'<text x="16" y="{h / 2}" transform="rotate(-90 16 {h / 2})" text-anchor="middle">training loss (median of {size} steps, log)</text>']
    for step in range(0, x1 + 1, max(1000, (x1 // 10) // 1000 * 1000)):
        svg.append(f'<text x="{X(step):.1f}" y="{h - m + 16}" text-anchor="middle">{step}</text>')
    for e in range(math.floor(y0 * 4), math.ceil(y1 * 4) + 1):
        v = 10 ** (e / 4)
        if y0 <= e / 4 <= y1:
            svg.append(f'<text x="{m - 6}" y="{Y(v) + 4:.1f}" text-anchor="end">{v:.1e}</text>')
    for i, (label, s) in enumerate(series):
        c = colours[i % len(colours)]
        pts = " ".join(f"{X(x):.1f},{Y(y):.1f}" for x, y in s)
        svg.append(f'<polyline fill="none" stroke="{c}" stroke-width="2" points="{pts}"/>')
        svg.append(f'<text x="{w - m - 4}" y="{m + 16 * i}" text-anchor="end" fill="{c}">{label}</text>')
    svg.append("</svg>")
    open(out, "w").write("\n".join(svg) + "\n")


if __name__ == "__main__":
    main()
