#!/usr/bin/env python3
"""Import cycles among sibling modules of a Rust crate, from the source text.

Usage: scripts/module-cycles.py CRATE_SRC [CRATE_SRC ...] [--deny DIR ...]

For every directory of each crate's src/, the sibling modules (`x.rs` files and `x/`
folders) form a graph: module m depends on sibling s when m's files name it through
`crate::<path>::s`, `super::s` (from m.rs or m/mod.rs) or `super::super::s` (from m/y.rs),
single or in a `{...}` group. Comments are ignored; `#[cfg(test)]` code counts (a test that
reaches a sibling is a dependency too). Prints each directory's cycles; exits 1 when a
directory given with --deny (relative to the working directory) has one.
"""
import pathlib
import re
import sys


def strip_comments(text):
    return re.sub(r"//[^\n]*", "", text)


def names(text, prefix):
    """Module names that follow `prefix` (a regex) as `prefix name` or `prefix {a, b::c}`."""
    found = set(re.findall(prefix + r"(\w+)", text))
    for group in re.findall(prefix + r"\{([^}]*)\}", text):
        found |= {w.strip().split("::")[0] for w in group.split(",") if w.strip()}
    return found


def module_path(src, d):
    rel = d.relative_to(src).parts
    return "::".join(rel)


def siblings(d):
    mods = {p.stem for p in d.glob("*.rs")} - {"mod", "lib", "main"}
    mods |= {p.name for p in d.iterdir() if p.is_dir() and (p / "mod.rs").exists()}
    return mods


def deps_of(src, d, m, mods):
    path = module_path(src, d)
    crate_prefix = r"\bcrate::" + (re.escape(path) + "::" if path else "")
    files = []
    if (d / f"{m}.rs").exists():
        files.append((d / f"{m}.rs", r"\bsuper::"))
    sub = d / m
    if sub.is_dir():
        for f in sub.rglob("*.rs"):
            depth = len(f.relative_to(sub).parts) - (1 if f.name == "mod.rs" else 0)
            files.append((f, r"\b" + "super::" * depth))
    deps = set()
    for f, up in files:
        text = strip_comments(f.read_text())
        deps |= names(text, crate_prefix) | names(text, up + r"(?!super)")
    return sorted((deps & mods) - {m})


def cycles(graph):
    index, low, stack, on, out, n = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = n[0]
        n[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph[v]:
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
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def main(argv):
    deny, roots, mode = set(), [], "root"
    for a in argv:
        if a == "--deny":
            mode = "deny"
        elif mode == "deny":
            deny.add(pathlib.Path(a).resolve())
        else:
            roots.append(pathlib.Path(a))
    failed = False
    for src in roots:
        for d in sorted([src, *[p for p in src.rglob("*") if p.is_dir()]]):
            mods = siblings(d)
            if len(mods) < 2:
                continue
            graph = {m: deps_of(src, d, m, mods) for m in mods}
            found = cycles(graph)
            if found:
                denied = d.resolve() in deny
                failed |= denied
                tag = "denied" if denied else "cycle"
                for c in found:
                    print(f"{tag}: {d}: {' <-> '.join(c)}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
