#!/usr/bin/env python3
"""Fail on any import cycle between the modules of a crate (see ARCHITECTURE.md, "The import check").

For every crate under `crates/*/src`, and the root package's `src/`, this builds the crate's module
graph from its files and reports every strongly connected component of more than one module:

- modules: `lib.rs` (or `main.rs` without a `lib.rs`) is the root `crate`; `foo.rs` and
  `foo/mod.rs` are `foo`; `foo/bar.rs` is `foo::bar`. Files under `src/bin/` are other crates and are
  skipped. Inline `mod x { ... }` blocks belong to their file.
- edges, from the importing module to the deepest module of the imported path that is a file
  (`crate::world::spawn::Spawn` goes to `world::spawn` if that is a file, else to `world`):
  `use` and `pub use` items (grouped trees `use crate::{a, b::c}` included), paths resolved
  relative to the current module (`self::`, `super::`, and a bare child-module name), and inline
  paths in code (`crate::a::b`, `super::x`, `$crate::y`).
- ignored: comments (so doc comments and their code blocks), string and character literals,
  `#[cfg(test)]` items (a `mod tests { ... }` block, or a `mod tests;` file), `mod` declarations
  themselves (a parent declaring `mod child;` is no edge; a parent importing the child's items is),
  visibility paths `pub(in crate::a)`, and self-edges.

An import of a parent's item by a child (`use super::X`, `use crate::Error` re-exported by the root)
is an edge child -> parent, so a root that re-exports a child's item (`pub use child::X`) and a
child that imports through the root form a cycle.

Usage: check_imports.py [--root DIR] [--self-test]. Exit 0 when no crate has a cycle, 1 when one does
(the report lists the files and the import lines that form each cycle), 2 on a usage error.
Python 3.8+, standard library only.
"""

from __future__ import annotations

import argparse
import os
import re
import sys
import tempfile
from dataclasses import dataclass, field

Module = tuple  # a module path: () is the crate root, ("world", "spawn") is world::spawn


# ---------------------------------------------------------------------------------------------------
# Lexing: blank out comments and literals, keeping every newline so that positions keep their lines.


def _blank(text: str) -> str:
    """`text` with every character but newlines replaced by a space."""
    return re.sub(r"[^\n]", " ", text)


def strip_comments_and_literals(src: str) -> str:
    """Comments (nested block comments included), strings, raw strings, byte strings and character
    literals replaced by spaces; lifetimes and everything else kept."""
    out = []
    i, n = 0, len(src)
    while i < n:
        c = src[i]
        nxt = src[i + 1] if i + 1 < n else ""
        if c == "/" and nxt == "/":
            j = src.find("\n", i)
            j = n if j < 0 else j
            out.append(_blank(src[i:j]))
            i = j
        elif c == "/" and nxt == "*":
            depth, j = 1, i + 2
            while j < n and depth:
                if src.startswith("/*", j):
                    depth, j = depth + 1, j + 2
                elif src.startswith("*/", j):
                    depth, j = depth - 1, j + 2
                else:
                    j += 1
            out.append(_blank(src[i:j]))
            i = j
        elif c in "rb" and (i == 0 or not (src[i - 1].isalnum() or src[i - 1] == "_")):
            m = re.compile(r'(?:br|rb|r)(#*)"').match(src, i)
            if m:
                close = '"' + m.group(1)
                j = src.find(close, m.end())
                j = n if j < 0 else j + len(close)
                out.append(_blank(src[i:j]))
                i = j
            elif c == "b" and nxt in "\"'":
                j = _end_of_quoted(src, i + 1)
                out.append(_blank(src[i:j]))
                i = j
            else:
                out.append(c)
                i += 1
        elif c == '"':
            j = _end_of_quoted(src, i)
            out.append(_blank(src[i:j]))
            i = j
        elif c == "'":
            # A character literal ('a', '\n', '\u{1F600}') or a lifetime / label ('a, 'static).
            if nxt == "\\":
                j = src.find("'", i + 3)
                j = n if j < 0 else j + 1
                out.append(_blank(src[i:j]))
                i = j
            elif i + 2 < n and src[i + 2] == "'":
                out.append(_blank(src[i : i + 3]))
                i += 3
            else:
                out.append(c)
                i += 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def _end_of_quoted(src: str, i: int) -> int:
    """Index just past the quoted literal that opens at `src[i]` (`"` or `'`), escapes honoured."""
    quote, j, n = src[i], i + 1, len(src)
    while j < n:
        if src[j] == "\\":
            j += 2
        elif src[j] == quote:
            return j + 1
        else:
            j += 1
    return n


def _matching(text: str, i: int, open_: str, close: str) -> int:
    """Index just past the bracket that closes the one at `text[i]`."""
    depth, j, n = 0, i, len(text)
    while j < n:
        if text[j] == open_:
            depth += 1
        elif text[j] == close:
            depth -= 1
            if depth == 0:
                return j + 1
        j += 1
    return n


CFG_TEST = re.compile(r"#\s*\[\s*cfg\s*\(\s*test\s*\)\s*\]")
ATTRIBUTE = re.compile(r"\s*#\s*!?\s*\[")
MOD_DECL = re.compile(r"\s*(?:pub\s*(?:\([^)]*\))?\s*)?mod\s+(?:r#)?(\w+)\s*;")


def strip_cfg_test(text: str) -> tuple[str, list[str]]:
    """`text` with every `#[cfg(test)]` item blanked out, and the names of `#[cfg(test)] mod x;`
    file modules (which the caller drops from the graph)."""
    test_files = []
    while True:
        m = CFG_TEST.search(text)
        if not m:
            return text, test_files
        j = m.end()
        while True:  # further attributes on the same item
            a = ATTRIBUTE.match(text, j)
            if not a:
                break
            j = _matching(text, a.end() - 1, "[", "]")
        d = MOD_DECL.match(text, j)
        if d:
            test_files.append(d.group(1))
            end = d.end()
        else:
            # The item ends at its first `;` outside brackets, or at the brace closing its body.
            end, k, depth = len(text), j, 0
            while k < len(text):
                ch = text[k]
                if ch in "([":
                    depth += 1
                elif ch in ")]":
                    depth -= 1
                elif ch == ";" and depth == 0:
                    end = k + 1
                    break
                elif ch == "{" and depth == 0:
                    end = _matching(text, k, "{", "}")
                    break
                k += 1
        text = text[: m.start()] + _blank(text[m.start() : end]) + text[end:]


# ---------------------------------------------------------------------------------------------------
# The crate's files and modules.


@dataclass
class SourceFile:
    path: str  # relative to the root, for the report
    module: Module
    original: list  # the original lines
    text: str = ""  # comments, literals and test items blanked out
    inline: list = field(default_factory=list)  # (start, end, name) of inline `mod x { }` blocks
    test_children: list = field(default_factory=list)  # `#[cfg(test)] mod x;` names


@dataclass
class Edge:
    source: Module
    target: Module
    path: str  # the importing file
    line: int  # 1-based
    text: str  # the import as written, on one line


@dataclass
class Crate:
    name: str
    src: str
    files: dict  # Module -> SourceFile
    edges: list  # Edge


def module_of(rel: str):
    """The module a file (relative to `src/`, `/`-separated) stands for, or None when it is not a
    module of the library crate."""
    parts = rel[:-3].split("/")
    if parts[0] == "bin":
        return None
    if parts == ["lib"] or parts == ["main"]:
        return ()
    if parts[-1] == "mod":
        parts = parts[:-1]
    return tuple(parts)


def crate_name(crate_dir: str) -> str:
    try:
        with open(os.path.join(crate_dir, "Cargo.toml"), encoding="utf-8") as f:
            in_package = False
            for line in f:
                s = line.strip()
                if s.startswith("["):
                    in_package = s == "[package]"
                elif in_package:
                    m = re.match(r'name\s*=\s*"([^"]+)"', s)
                    if m:
                        return m.group(1)
    except OSError:
        pass
    return os.path.basename(os.path.abspath(crate_dir))


def load_crate(root: str, crate_dir: str) -> Crate:
    src = os.path.join(crate_dir, "src")
    has_lib = os.path.exists(os.path.join(src, "lib.rs"))
    files = {}
    for dirpath, dirnames, filenames in os.walk(src):
        dirnames.sort()
        for fn in sorted(filenames):
            if not fn.endswith(".rs"):
                continue
            full = os.path.join(dirpath, fn)
            rel = os.path.relpath(full, src).replace(os.sep, "/")
            if rel == "main.rs" and has_lib:
                continue
            mod = module_of(rel)
            if mod is None:
                continue
            with open(full, encoding="utf-8") as f:
                original = f.read()
            text = strip_comments_and_literals(original)
            sf = SourceFile(os.path.relpath(full, root).replace(os.sep, "/"), mod, original.splitlines())
            sf.text, tests = strip_cfg_test(text)
            sf.test_children = tests
            files[mod] = sf
    # Drop `#[cfg(test)] mod x;` files and everything under them.
    dropped = [f.module + (t,) for f in files.values() for t in f.test_children]
    for d in dropped:
        for m in list(files):
            if m[: len(d)] == d:
                del files[m]
    for sf in files.values():
        sf.inline = inline_modules(sf.text)
    crate = Crate(crate_name(crate_dir), src, files, [])
    crate.edges = collect_edges(crate)
    return crate


INLINE_MOD = re.compile(r"(?<![\w])mod\s+(?:r#)?(\w+)\s*\{")


def inline_modules(text: str) -> list:
    return [(m.start(), _matching(text, m.end() - 1, "{", "}"), m.group(1)) for m in INLINE_MOD.finditer(text)]


# ---------------------------------------------------------------------------------------------------
# Edges.

USE = re.compile(r"(?<![\w$])use\s")
VISIBILITY_PATH = re.compile(r"pub\s*\(\s*in\s+[^)]*\)")
INLINE_PATH = re.compile(r"(?<![\w:$])(\$crate|crate|self|super)((?:\s*::\s*(?:r#)?\w+)+)")
BARE_PATH = re.compile(r"(?<![\w:$.])(?:r#)?([A-Za-z_]\w*)((?:\s*::\s*(?:r#)?\w+)+)")
TOKEN = re.compile(r"\$crate|::|[{},*;]|(?:r#)?\w+")


def parse_use_tree(tokens: list) -> list:
    """The full paths (lists of segments) a `use` tree names: `crate::{a, b::{self, c}}` gives
    crate::a, crate::b and crate::b::c. Renames and globs end a path. A leading `::` marks an
    external path (returned with a first segment `::`)."""
    pos = 0

    def tree(prefix: list) -> list:
        nonlocal pos
        segs = list(prefix)
        if pos < len(tokens) and tokens[pos] == "::":
            if not segs:
                segs.append("::")
            pos += 1
        while pos < len(tokens):
            t = tokens[pos]
            if t == "{":
                pos += 1
                out = []
                while pos < len(tokens) and tokens[pos] != "}":
                    if tokens[pos] == ",":
                        pos += 1
                        continue
                    out += tree(segs)
                pos += 1  # the `}`
                return out
            if t == "*":
                pos += 1
                return [segs]
            if t in (",", "}"):
                return [segs]
            if t == "as":  # `self as y`
                pos += 2
                return [segs]
            if t == "self" and segs:
                pos += 1  # `a::{self}` is `a`
                continue
            segs.append(t[2:] if t.startswith("r#") else t)
            pos += 1
            if pos < len(tokens) and tokens[pos] == "::":
                pos += 1
                continue
            if pos < len(tokens) and tokens[pos] == "as":
                pos += 2  # `x as y` names x
            return [segs]
        return [segs]

    return tree([])


def collect_edges(crate: Crate) -> list:
    # Every module path, inline ones included, mapped to the file module that holds it.
    holder = {m: m for m in crate.files}
    for sf in crate.files.values():
        for start, _, _ in sf.inline:
            holder[inline_path(sf, start + 1)] = sf.module
    edges = []
    for sf in crate.files.values():
        text = VISIBILITY_PATH.sub(lambda m: "pub" + _blank(m.group(0))[3:], sf.text)
        found = []  # (position, segments, written)
        # `use` items first; then they are blanked so that the inline scan does not see them again.
        for m in USE.finditer(text):
            end = text.find(";", m.end())
            end = len(text) if end < 0 else end
            body = text[m.end() : end]
            for segs in parse_use_tree(TOKEN.findall(body)):
                found.append((m.start(), segs, "use " + " ".join(body.split()) + ";"))
        for m in reversed(list(USE.finditer(text))):
            end = text.find(";", m.end())
            end = len(text) if end < 0 else end + 1
            text = text[: m.start()] + _blank(text[m.start() : end]) + text[end:]
        for m in INLINE_PATH.finditer(text):
            segs = [m.group(1).lstrip("$")] + [s.strip().replace("r#", "") for s in m.group(2).split("::")[1:]]
            found.append((m.start(), segs, "".join(m.group(0).split())))
        for m in BARE_PATH.finditer(text):
            if m.group(1) in ("crate", "self", "super", "Self"):
                continue
            segs = [m.group(1)] + [s.strip().replace("r#", "") for s in m.group(2).split("::")[1:]]
            found.append((m.start(), segs, "".join(m.group(0).split())))
        for pos, segs, written in found:
            here = inline_path(sf, pos)
            target = resolve(segs, here, holder)
            if target is None or target == sf.module:
                continue
            line = text.count("\n", 0, pos) + 1
            edges.append(Edge(sf.module, target, sf.path, line, written))
    return edges


def inline_path(sf: SourceFile, pos: int) -> Module:
    """The module at `pos` in `sf`: its file's, plus the inline `mod x { }` blocks around `pos`."""
    names = [name for start, end, name in sorted(sf.inline) if start < pos < end]
    return sf.module + tuple(names)


def resolve(segs: list, here: Module, holder: dict):
    """The file module a path names from module `here`, or None (external crate, std, or an item
    of the current module)."""
    if not segs or segs[0] == "::":
        return None
    segs = ["crate" if s == "$crate" else s for s in segs]
    head, rest = segs[0], segs[1:]
    if head == "crate":
        base = ()
    elif head == "self":
        base = here
    elif head == "super":
        base, i = here, 0
        while i < len(segs) and segs[i] == "super":
            if not base:
                return None
            base, i = base[:-1], i + 1
        rest = segs[i:]
    elif here + (head,) in holder:
        base, rest = here + (head,), rest  # a child module, named bare (2018 paths)
    else:
        return None
    full = base + tuple(rest)
    for k in range(len(full), -1, -1):
        if full[:k] in holder:
            return holder[full[:k]]
    return None


# ---------------------------------------------------------------------------------------------------
# Cycles.


def strongly_connected(nodes: list, edges: list) -> list:
    """Tarjan's strongly connected components of more than one node, each sorted, in sorted order."""
    succ = {n: sorted({e.target for e in edges if e.source == n and e.target in nodes}) for n in nodes}
    index, low, on_stack, stack, out = {}, {}, set(), [], []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in succ[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    sys.setrecursionlimit(max(1000, 10 * len(nodes) + 100))
    for n in sorted(nodes):
        if n not in index:
            visit(n)
    return sorted(out)


def name(m: Module) -> str:
    return "::".join(m) if m else "crate"


def shortest_cycle(comp: list, edges: list) -> list:
    """A shortest cycle through the first module of `comp`, within `comp`."""
    inside = set(comp)
    succ = {}
    for e in edges:
        if e.source in inside and e.target in inside:
            succ.setdefault(e.source, set()).add(e.target)
    start = comp[0]
    prev, frontier = {start: None}, [start]
    while frontier:
        nxt = []
        for v in frontier:
            for w in sorted(succ.get(v, ())):
                if w == start:
                    path = [v]
                    while prev[path[-1]] is not None:
                        path.append(prev[path[-1]])
                    return list(reversed(path)) + [start]
                if w not in prev:
                    prev[w] = v
                    nxt.append(w)
        frontier = nxt
    return comp


def check(root: str) -> tuple[list, list]:
    """The crates under `root` and, for each cycle, (crate, modules)."""
    dirs = []
    crates_dir = os.path.join(root, "crates")
    if os.path.isdir(crates_dir):
        for d in sorted(os.listdir(crates_dir)):
            if os.path.isdir(os.path.join(crates_dir, d, "src")):
                dirs.append(os.path.join(crates_dir, d))
    if os.path.isdir(os.path.join(root, "src")):
        dirs.append(root)
    crates = [load_crate(root, d) for d in dirs]
    cycles = [(c, comp) for c in crates for comp in strongly_connected(list(c.files), c.edges)]
    return crates, cycles


def report(crates: list, cycles: list, out=sys.stdout) -> int:
    modules = sum(len(c.files) for c in crates)
    for crate, comp in cycles:
        print(f"check_imports: cycle in {crate.name} between {len(comp)} modules: "
              + " -> ".join(name(m) for m in shortest_cycle(comp, crate.edges)), file=out)
        for m in comp:
            print(f"  {crate.files[m].path}  ({name(m)})", file=out)
        inside = set(comp)
        seen = set()
        for e in sorted(crate.edges, key=lambda e: (e.source, e.target, e.line)):
            if e.source in inside and e.target in inside and (e.source, e.target, e.line) not in seen:
                seen.add((e.source, e.target, e.line))
                text = e.text if len(e.text) <= 140 else e.text[:137] + "..."
                print(f"    {name(e.source)} -> {name(e.target)}: {e.path}:{e.line}: {text}", file=out)
    if cycles:
        print(f"check_imports: {len(crates)} crates, {modules} modules, {len(cycles)} "
              f"cycle{'s' if len(cycles) != 1 else ''}", file=out)
        return 1
    print(f"check_imports: {len(crates)} crates, {modules} modules, no cycles", file=out)
    return 0


# ---------------------------------------------------------------------------------------------------
# Self-test.

ACYCLIC = {
    "Cargo.toml": '[package]\nname = "good"\n',
    "src/lib.rs": """//! Root. A doc example that would close a cycle if it counted:
//! ```
//! use good::world::Thing; // crate::leaf::x
//! ```
pub mod leaf;
pub(crate) mod world;
pub use leaf::Leaf;
/* a block comment: use crate::world::step; /* nested: crate::world */ */
const S: &str = "use crate::world::step::Plan; crate::world";
const R: &str = r#"crate::world::step "quoted" "#;
const C: char = '"';
fn f<'a>(x: &'a str) -> &'a str { x }
""",
    "src/leaf.rs": """use core::fmt;
/// [`crate::world::World`] in a doc link does not count.
pub struct Leaf;
#[cfg(test)]
mod tests {
    use crate::world::World;
    use super::*;
}
""",
    "src/world/mod.rs": """mod step;
#[cfg(test)]
mod test_support;
use self::step::Plan;
use crate::leaf::Leaf;
pub struct World(Leaf, Plan);
""",
    "src/world/step.rs": """use super::super::leaf::{self, Leaf};
pub(in crate::world) struct Plan;
fn g() -> leaf::Leaf { crate::leaf::Leaf }
""",
    "src/world/test_support.rs": "use crate::world::step::Plan;\nuse crate::world::World;\n",
}

CYCLIC = {
    "Cargo.toml": '[package]\nname = "bad"\n',
    "src/lib.rs": "mod a;\nmod b;\nmod c;\npub use c::Thing;\n",
    "src/a.rs": "use crate::{b::{self, Bee}, c};\npub struct Ay;\n",
    "src/b.rs": "pub struct Bee;\nfn f() -> super::a::Ay {\n    crate::a::Ay\n}\n",
    # c imports a re-export of the root, which re-exports c: c -> crate -> c.
    "src/c.rs": "pub struct Thing;\nfn g() { let _ = crate::Thing; }\n",
}


def _write_tree(base: str, tree: dict) -> None:
    for rel, text in tree.items():
        full = os.path.join(base, rel)
        os.makedirs(os.path.dirname(full), exist_ok=True)
        with open(full, "w", encoding="utf-8") as f:
            f.write(text)


def self_test() -> int:
    with tempfile.TemporaryDirectory() as tmp:
        good, bad = os.path.join(tmp, "good"), os.path.join(tmp, "bad")
        _write_tree(os.path.join(good, "crates", "good"), ACYCLIC)
        _write_tree(os.path.join(bad, "crates", "bad"), CYCLIC)

        crates, cycles = check(good)
        assert [c.name for c in crates] == ["good"], crates
        g = crates[0]
        assert sorted(g.files) == [(), ("leaf",), ("world",), ("world", "step")], sorted(g.files)
        got = sorted({(e.source, e.target) for e in g.edges})
        want = [
            ((), ("leaf",)),  # pub use leaf::Leaf
            (("world",), ("leaf",)),
            (("world",), ("world", "step")),  # use self::step::Plan: parent -> child counts
            (("world", "step"), ("leaf",)),  # super::super::leaf, grouped; crate::leaf inline
        ]
        assert got == want, got
        assert cycles == [], cycles
        with open(os.devnull, "w") as devnull:
            assert report(crates, cycles, out=devnull) == 0

        crates, cycles = check(bad)
        b = crates[0]
        got = sorted({(e.source, e.target) for e in b.edges})
        want = [
            ((), ("c",)),
            (("a",), ("b",)),
            (("a",), ("c",)),
            (("b",), ("a",)),
            (("c",), ()),
        ]
        assert got == want, got
        assert [comp for _, comp in cycles] == [[(), ("c",)], [("a",), ("b",)]], cycles
        lines = sorted((e.path.split("/")[-1], e.line) for e in b.edges if e.source == ("b",))
        assert lines == [("b.rs", 2), ("b.rs", 3)], lines
        with open(os.devnull, "w") as devnull:
            assert report(crates, cycles, out=devnull) == 1

    # The lexer on its own.
    s = strip_comments_and_literals('a /* x /* y */ z */ b "c\\"d" \'e\' \'f g // h\nbr##"i"## j')
    assert s.split() == ["a", "b", "'f", "g", "j"], s.split()
    assert parse_use_tree(TOKEN.findall("crate::{a, b::{self, c as d}, e::*}")) == [
        ["crate", "a"], ["crate", "b"], ["crate", "b", "c"], ["crate", "e"]]
    print("check_imports: self-test passed")
    return 0


def main(argv=None) -> int:
    here = os.path.dirname(os.path.abspath(__file__))
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--root", default=os.path.dirname(here), help="the repository root (default: the script's parent)")
    p.add_argument("--self-test", action="store_true", help="check the checker on two built-in trees")
    args = p.parse_args(argv)
    if args.self_test:
        return self_test()
    crates, cycles = check(args.root)
    return report(crates, cycles)


if __name__ == "__main__":
    sys.exit(main())
