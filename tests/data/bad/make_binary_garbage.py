#!/usr/bin/env python3
"""Writes binary_garbage.obj: 604 seeded pseudo-random bytes with NUL and high bytes.

The seed is advanced from 12111 until no line's first token is a statement the loader acts on
(v, f, fo, usemtl, mtllib) and the bytes hold a NUL and at least two newlines, so the file's only
problem is that it defines no polygons. Deterministic: rerunning writes the same bytes.
"""
import os
import random

ACTIVE = {b"v", b"f", b"fo", b"usemtl", b"mtllib"}


def first_tokens(data):
    for line in data.split(b"\n"):
        for sep in (b"\t", b"\r", b"\v", b"\f"):
            line = line.replace(sep, b" ")
        tokens = [t for t in line.split(b" ") if t]
        if tokens:
            yield tokens[0]


seed = 12111
while True:
    rng = random.Random(seed)
    data = b"\x00\x01\xff\xfe" + bytes(rng.randrange(256) for _ in range(600))
    if b"\x00" in data and data.count(b"\n") >= 2 and not any(t in ACTIVE for t in first_tokens(data)):
        break
    seed += 1

out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "binary_garbage.obj")
with open(out, "wb") as f:
    f.write(data)
newlines, nuls = data.count(b"\n"), data.count(b"\0")
print(f"{out}: seed {seed}, {len(data)} bytes, {newlines} newlines, {nuls} NULs")
