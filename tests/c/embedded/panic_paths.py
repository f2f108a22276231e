#!/usr/bin/env python3
"""Is a Rust panic reachable from hialpha's C API in a linked Cortex-M ELF?

`--gc-sections` alone proves too little: a trait object's vtable keeps its `Debug::fmt` entry
(and so float formatting and its panics) linked even though no step ever formats. This walks
the call graph instead: roots are the exported `hialpha_*` functions plus every address-taken
function of a hialpha type (vtable entries) except its `core::fmt` trait implementations;
edges are direct branches (bl/b/b.w/b<cond>.w) to a function's start. It fails, printing the
path, when any `core::panicking` function, the panic handler or a slice/unwrap failure is
reachable. With --include-fmt the formatting impls are roots too (a self-test: that must find
a path whenever the binary links a formatter that can panic).

Usage: panic_paths.py [--include-fmt] firmware.elf   (needs arm-none-eabi-objdump and -nm)
"""
import bisect
import collections
import re
import subprocess
import sys

PANIC = re.compile(r"core::panicking::|rust_begin_unwind|slice_index_fail|slice_end_index_len_fail|"
                   r"slice_start_index_len_fail|unwrap_failed|expect_failed|panic_bounds_check")


def run(*cmd):
    return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout


def main(argv):
    include_fmt = "--include-fmt" in argv
    elf = [a for a in argv if not a.startswith("--")][0]
    funcs = {}
    for line in run("arm-none-eabi-nm", "-C", "--defined-only", elf).splitlines():
        parts = line.split(" ", 2)
        if len(parts) == 3 and parts[1] in "tTwW":
            funcs[int(parts[0], 16) & ~1] = parts[2]
    starts = sorted(funcs)

    calls = collections.defaultdict(set)
    cur = None
    for line in run("arm-none-eabi-objdump", "-d", "-C", elf).splitlines():
        m = re.match(r"^([0-9a-f]+) <(.*)>:$", line)
        if m:
            cur = funcs.get(int(m.group(1), 16), m.group(2))
            continue
        m = re.search(r"\tb(?:l|eq|ne|cs|cc|mi|pl|vs|vc|hi|ls|ge|lt|gt|le|al)?(?:\.w|\.n)?\s+([0-9a-f]+) <", line)
        if m and cur:
            target = int(m.group(1), 16)
            if target in funcs and funcs[target] != cur:
                calls[cur].add(funcs[target])

    # Address-taken functions: aligned words anywhere in the image equal to start | 1 (Thumb).
    taken = set()
    dump = run("arm-none-eabi-objdump", "-s", elf)
    for line in dump.splitlines():
        m = re.match(r"^ ([0-9a-f]+) ((?:[0-9a-f]{8} ?){1,4})", line)
        if not m:
            continue
        for w in m.group(2).split():
            v = int.from_bytes(bytes.fromhex(w), "little")
            if v & 1 and (v & ~1) in funcs:
                taken.add(funcs[v & ~1])

    def is_fmt(name):
        return "core::fmt::" in name or name.startswith("core::fmt")

    roots = [n for n in funcs.values() if n.startswith("hialpha_")]
    # Only the project's own address-taken functions (trait-object methods of hialpha types):
    # core's internal tables (formatting) are reachable only through core::fmt.
    roots += [n for n in taken if "hialpha" in n and (include_fmt or not is_fmt(n))]
    parent = {r: None for r in roots}
    queue = collections.deque(roots)
    while queue:
        f = queue.popleft()
        if PANIC.search(f):
            chain = [f]
            while parent[chain[-1]] is not None:
                chain.append(parent[chain[-1]])
            print("panic reachable:\n  " + "\n  <- ".join(chain))
            return 1
        for g in calls.get(f, ()):
            if g not in parent:
                parent[g] = f
                queue.append(g)
    print(f"no panic reachable from {sum(n.startswith('hialpha_') for n in roots)} API functions "
          f"and {len(roots) - sum(n.startswith('hialpha_') for n in roots)} address-taken functions "
          f"({len(parent)} functions visited)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
