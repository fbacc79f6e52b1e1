#!/usr/bin/env python3
"""Compare two output trees byte for byte (tools/compare_outputs.sh): every file but
summary.json. A scenario echo that differs only in a documentation path of a library
source comment, and a checkpoint that differs only in its header's scenario hash (bytes
38-69, the SHA-256 of that echo), are counted apart; anything else is a difference and the
exit code is 1."""
import os
import sys

old, new = sys.argv[1], sys.argv[2]
same = echo = ckpt = 0
bad = []
for dirpath, _, files in os.walk(new):
    for f in files:
        if f == "summary.json":
            continue
        pn = os.path.join(dirpath, f)
        po = os.path.join(old, os.path.relpath(pn, new))
        a = open(po, "rb").read() if os.path.exists(po) else None
        b = open(pn, "rb").read()
        if a == b:
            same += 1
        elif a is not None and f == "scenario.toml" and a.replace(b"VALIDATION.md", b"docs/validation.md") == b:
            echo += 1
        elif a is not None and f.endswith(".ckpt") and len(a) == len(b) and a[:37] == b[:37] and a[69:] == b[69:]:
            ckpt += 1
        else:
            bad.append(os.path.relpath(pn, new))
print(f"{same + echo + ckpt + len(bad)} files: {same} identical, {echo} scenario echoes that differ "
      f"only in a documentation path, {ckpt} checkpoints that differ only in the scenario hash, "
      f"{len(bad)} other differences")
for p in bad[:20]:
    print("  differs:", p)
sys.exit(1 if bad else 0)
