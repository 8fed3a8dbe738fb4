#!/usr/bin/env python3
"""Import cycles between the modules of one crate.

Reads every `.rs` file under `<crate>/src`, maps each file to its module path
(`src/a/b.rs` and `src/a/b/mod.rs` are `a::b`), collects the modules each file names in
`use crate::…`, `use super::…`, `crate::…::` and `super::…::` paths (outside `#[cfg(test)]`
blocks, whose `use super::*` is a child's view of its parent), resolves each path to the
longest existing module prefix, and prints every strongly connected component of more than
one module (and every pair A ↔ B inside it). A module's own submodules do not count as a
cycle with it (`mod.rs` declaring `mod x;` and `x` using `super::` is the tree, not a cycle).

Usage: tools/import_cycles.py crates/armkit-collision [crates/…]   (exit 1 if a cycle exists)
"""
import os
import re
import sys

PATH = re.compile(r"\b(crate|super)((?:::[A-Za-z_][A-Za-z0-9_]*)+)")
USE_GROUP = re.compile(r"\buse\s+(crate|super)((?:::[A-Za-z_][A-Za-z0-9_]*)*)::\{([^;]*)\};", re.S)


def module_of(src, path):
    rel = os.path.relpath(path, src)[:-3].split(os.sep)
    if rel[-1] in ("mod", "lib", "main"):
        rel = rel[:-1]
    return tuple(rel)


def strip_tests(text):
    """Drops `#[cfg(test)] mod … { … }` blocks (brace matched)."""
    out, i = [], 0
    for m in re.finditer(r"#\[cfg\(test\)\]\s*(pub(\([a-z]+\))?\s+)?mod\s+\w+\s*\{", text):
        if m.start() < i:
            continue
        out.append(text[i:m.start()])
        depth, j = 1, m.end()
        while j < len(text) and depth:
            depth += {"{": 1, "}": -1}.get(text[j], 0)
            j += 1
        i = j
    out.append(text[i:])
    return "".join(out)


def strip_comments(text):
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    return "\n".join(line.split("//")[0] for line in text.splitlines())


def paths_in(module, text):
    """Every `crate::`/`super::` path in `text`, as absolute module-path lists."""
    paths = []
    for m in USE_GROUP.finditer(text):
        base = [m.group(1)] + [p for p in m.group(2).split("::") if p]
        for item in re.split(r"[,{}\s]+", m.group(3)):
            item = item.split("::")
            paths.append(base + [p for p in item if p and p != "self"])
    for m in PATH.finditer(text):
        paths.append([m.group(1)] + [p for p in m.group(2).split("::") if p])
    out = []
    for p in paths:
        if p[0] == "crate":
            out.append(p[1:])
        else:
            up, parts = list(module), p
            while parts and parts[0] == "super":
                up, parts = up[:-1], parts[1:]
            out.append(up + parts)
    return out


def resolve(parts, modules, reexports):
    """The module that defines what `parts` names: the longest module prefix, followed
    through `pub use` re-exports (`crate::Shape` is `shape` when lib.rs re-exports it)."""
    for _ in range(8):
        best = ()
        for k in range(len(parts), 0, -1):
            if tuple(parts[:k]) in modules:
                best = tuple(parts[:k])
                break
        rest = parts[len(best):]
        if rest and rest[0] in reexports.get(best, {}):
            parts = list(reexports[best][rest[0]]) + rest[1:]
            continue
        return best or None
    return None


def targets(module, text, modules, reexports):
    """Modules named by paths in `text`, seen from `module`."""
    found = set()
    for parts in paths_in(module, text):
        best = resolve(parts, modules, reexports)
        if best is None or best == module:
            continue
        # A module and its ancestors/descendants form the tree, not a cycle.
        if best == module[: len(best)] or module == best[: len(module)]:
            continue
        found.add(best)
    return found


def scc(graph):
    index, low, stack, on, out, n = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = n[0]
        n[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph.get(v, ()):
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
            out.append(comp)

    sys.setrecursionlimit(10000)
    for v in list(graph):
        if v not in index:
            visit(v)
    return out


def main():
    bad = False
    for crate in sys.argv[1:]:
        src = os.path.join(crate, "src")
        files = {}
        for root, _, names in os.walk(src):
            for name in names:
                if name.endswith(".rs"):
                    path = os.path.join(root, name)
                    files[module_of(src, path)] = path
        modules = set(files)
        texts = {}
        for module, path in files.items():
            with open(path, encoding="utf-8") as f:
                texts[module] = strip_comments(strip_tests(f.read()))
        # `pub use a::b::{C, D}` / `pub use a::C` / `pub use self::a::C` in a module: name → path.
        reexports = {}
        for module, text in texts.items():
            for m in re.finditer(r"\bpub(?:\([a-z]+\))?\s+use\s+([^;]+);", text):
                body = m.group(1).replace("self::", "")
                g = re.match(r"([\w:]+)::\{([^}]*)\}", body.strip(), re.S)
                items = []
                if g:
                    base = g.group(1).split("::")
                    items = [base + i.strip().split("::") for i in g.group(2).split(",") if i.strip()]
                else:
                    items = [body.strip().split("::")]
                for it in items:
                    if it[0] == "crate":
                        absolute = it[1:]
                    elif it[0] == "super":
                        absolute = list(module[:-1]) + it[1:]
                    else:
                        absolute = list(module) + it
                    reexports.setdefault(module, {})[absolute[-1].split(" as ")[-1]] = absolute
        graph = {m: targets(m, t, modules, reexports) for m, t in texts.items()}
        name = os.path.basename(os.path.normpath(crate))
        comps = [sorted(c) for c in scc(graph) if len(c) > 1]
        if not comps:
            print(f"{name}: no import cycles ({len(modules)} modules)")
        for comp in comps:
            bad = True
            show = lambda m: "::".join(m) or "(root)"
            print(f"{name}: cycle among {', '.join(show(m) for m in comp)}")
            for a in comp:
                for b in sorted(graph[a]):
                    if b in comp and a in graph.get(b, ()) and a < b:
                        print(f"  {show(a)} <-> {show(b)}")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
