#!/usr/bin/env python3
"""The file-level dependency graph of a crate's `src/`, from its `use crate::…`, `use super::…`
and `pub use …` lines and the `crate::…` / `super::…` paths written in its code (outside
comments), and its cycles. Exit status 1 if there is a cycle.

    python3 scripts/module-graph.py crates/dpwm/src            # cycles only
    python3 scripts/module-graph.py crates/dpwm/src --graph    # and every file's imports

A path resolves to the deepest file it names (`crate::config::dpwm::X` → config/dpwm.rs,
`crate::config::X` → config/mod.rs); `mod x;` declarations are not edges, re-exports are. An
indented `use` is taken to be in an inline `mod` of its file.
"""

import re
import sys
from pathlib import Path

USE = re.compile(r"^([ \t]*)(?:pub(?:\([a-z]+\))?\s+)?use\s+([^;]+);", re.M)
# A path in code: `crate::a::b(…)`, `super::a::B`, not preceded by another path segment.
INLINE = re.compile(r"(?<![\w:])((?:crate|super)(?:::\w+)+)")
COMMENT = re.compile(r"//.*$", re.M)


def module_of(src: Path, f: Path) -> list[str]:
    parts = list(f.relative_to(src).with_suffix("").parts)
    if parts[-1] in ("mod", "lib"):
        parts = parts[:-1]
    return parts


def file_of(src: Path, parts: list[str]) -> Path | None:
    """The deepest existing file for the module path `parts` (or a prefix of it)."""
    for n in range(len(parts), -1, -1):
        p = parts[:n]
        for cand in ([src / "lib.rs"] if not p else [src.joinpath(*p).with_suffix(".rs"), src.joinpath(*p, "mod.rs")]):
            if cand.exists():
                return cand
    return None


def paths(tree: str) -> list[str]:
    """Expands `a::{b, c::{d}}` into `a::b`, `a::c::d`."""
    tree = re.sub(r"\s+", "", tree)
    m = re.match(r"^([^{]*)\{(.*)\}$", tree)
    if not m:
        return [tree]
    prefix, inner = m.groups()
    items, depth, cur = [], 0, ""
    for ch in inner:
        if ch == "," and depth == 0:
            items.append(cur)
            cur = ""
            continue
        depth += ch == "{"
        depth -= ch == "}"
        cur += ch
    items.append(cur)
    return [p for item in items if item for p in paths(prefix + item)]


def graph(src: Path) -> dict[Path, set[Path]]:
    edges: dict[Path, set[Path]] = {}
    for f in sorted(src.rglob("*.rs")):
        here = module_of(src, f)
        is_mod = f.name in ("mod.rs", "lib.rs")
        deps = set()
        text = re.sub(r"#\[cfg\(test\)\]\s*mod tests \{.*", "", f.read_text(), flags=re.S)
        code = USE.sub("", COMMENT.sub("", text))
        found = [(indent, p) for indent, tree in USE.findall(text) for p in paths(tree)]
        found += [("", p) for p in INLINE.findall(code)]
        for indent, p in found:
            if True:
                segs = [s for s in p.split("::") if s and s != "self"]
                if indent and segs[:1] == ["super"]:
                    segs = segs[1:]  # in an inline `mod`: its `super` is this file
                    if not segs or segs[0] not in ("crate", "super"):
                        continue
                if not segs:
                    continue
                if segs[0] == "crate":
                    target = segs[1:]
                elif segs[0] == "super":
                    base = here  # this file's module; each `super` is one level up
                    while segs and segs[0] == "super":
                        base, segs = base[:-1], segs[1:]
                    target = base + segs
                elif is_mod and (f.parent / (segs[0] + ".rs")).exists():
                    target = here + segs  # `pub use child::X` in a mod.rs
                else:
                    continue  # another crate
                dep = file_of(src, target)
                if dep is not None and dep != f:
                    deps.add(dep)
        edges[f] = deps
    return edges


def cycles(edges: dict[Path, set[Path]]) -> list[list[Path]]:
    """Strongly connected components with more than one file (Tarjan)."""
    index, low, stack, on, out, n = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = n[0]
        n[0] += 1
        stack.append(v)
        on.add(v)
        for w in edges.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(comp)

    for v in edges:
        if v not in index:
            visit(v)
    return out


def main() -> int:
    src = Path(sys.argv[1])
    edges = graph(src)
    if "--graph" in sys.argv:
        for f, deps in edges.items():
            names = sorted(str(d.relative_to(src)) for d in deps)
            print(f"{f.relative_to(src)}: {' '.join(names)}")
    found = cycles(edges)
    for comp in found:
        print("cycle:", " ".join(sorted(str(c.relative_to(src)) for c in comp)))
    print(f"{src}: {len(edges)} files, {sum(map(len, edges.values()))} imports, {len(found)} cycles")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
