#!/usr/bin/python3
"""Compares `pmtok encode --engine ENGINE` with the reference tokenizer's own sequences.

usage: scripts/compare_reference.py PMTOK REFERENCE.jsonl CORPUS_DIR [--engine reference] [-v]

REFERENCE.jsonl holds one {"path", "status", "tokens"} object per mesh (../shared/reference, see its
README); paths are relative to CORPUS_DIR. Prints how many accepted sequences are identical, how many
rejections agree, and with -v the first differing token of each mesh that differs.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile


def encode(pmtok, path, engine, out):
    r = subprocess.run([pmtok, "encode", path, "--engine", engine, "--format", "json", "-o", out],
                       capture_output=True, text=True)
    if r.returncode == 3:
        return None, r.stderr.strip()
    if r.returncode != 0:
        return None, "error: " + r.stderr.strip()
    with open(out) as f:
        return json.load(f)["tokens"], ""


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("pmtok")
    ap.add_argument("reference")
    ap.add_argument("corpus")
    ap.add_argument("--engine", default="reference")
    ap.add_argument("-v", "--verbose", action="store_true")
    a = ap.parse_args()
    accepted = identical = rejected = both_rejected = 0
    with tempfile.TemporaryDirectory() as tmp, open(a.reference) as lines:
        out = os.path.join(tmp, "tokens.json")
        for line in lines:
            case = json.loads(line)
            ours, why = encode(a.pmtok, os.path.join(a.corpus, case["path"]), a.engine, out)
            if case["status"] == "accepted":
                accepted += 1
                theirs = case["tokens"]
                if ours == theirs:
                    identical += 1
                elif a.verbose and ours is None:
                    print(f"{case['path']}: rejected: {why}")
                elif a.verbose:
                    i = next((k for k, (x, y) in enumerate(zip(ours, theirs)) if x != y), min(len(ours), len(theirs)))
                    print(f"{case['path']}: first difference at token {i} of {len(theirs)} (ours {len(ours)})")
            else:
                rejected += 1
                both_rejected += ours is None
                if a.verbose and ours is not None:
                    print(f"{case['path']}: the reference rejects it, {a.engine} accepts it")
    print(f"{a.engine}: {identical}/{accepted} identical, {both_rejected}/{rejected} rejected by both")
    return 0


if __name__ == "__main__":
    sys.exit(main())
