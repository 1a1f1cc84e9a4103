#!/usr/bin/env python3
"""Tables from pmtok_bench's JSON output (and pmtok_bench_memory's text output).

usage: report.py BENCH.json [MEMORY.txt ...] [--markdown]

Times are CPU times per iteration (the machine is shared; wall times are in the JSON). With
--benchmark_repetitions the minimum over the repetitions is used.
"""
import json
import re
import sys

TOOLS = ["encode_fast", "encode_cgal", "encode_reference", "cgal_edge_collapse", "openmesh_decimater",
         "meshopt_simplify", "build_cgal_mesh", "build_openmesh", "stage_validate", "stage_serialize", "decode", "mask"]

TO_MS = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}


def load(path):
    with open(path) as f:
        doc = json.load(f)
    runs = {}   # (tool, case) -> entry with the lowest cpu time
    errors = []
    for b in doc.get("benchmarks", []):
        if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "min":
            continue
        parts = b.get("run_name", b["name"]).split("/")
        if len(parts) < 2:
            continue
        key = (parts[0], parts[1])
        if b.get("error_occurred"):
            errors.append("%s/%s: %s" % (key[0], key[1], b.get("error_message", "")))
            continue
        b["cpu_ms"] = b["cpu_time"] * TO_MS[b.get("time_unit", "ns")]
        b["real_ms"] = b["real_time"] * TO_MS[b.get("time_unit", "ns")]
        if key not in runs or b["cpu_ms"] < runs[key]["cpu_ms"]:
            runs[key] = b
    return doc.get("context", {}), runs, errors


def cases_in_order(runs):
    seen = []
    for (_, case) in runs:
        if case not in seen:
            seen.append(case)
    return seen


def fmt_ms(x):
    if x is None:
        return "-"
    if x >= 100:
        return "%.0f" % x
    if x >= 10:
        return "%.1f" % x
    if x >= 1:
        return "%.2f" % x
    return "%.3f" % x


def fmt_ratio(x):
    return "-" if x is None else ("%.1fx" % x if x >= 10 else "%.2fx" % x)


def table(header, rows, markdown):
    widths = [max(len(str(r[i])) for r in [header] + rows) for i in range(len(header))]
    out = []
    if markdown:
        out.append("| " + " | ".join(str(h) for h in header) + " |")
        out.append("|" + "|".join("---:" if i else "---" for i in range(len(header))) + "|")
        for r in rows:
            out.append("| " + " | ".join(str(c) for c in r) + " |")
    else:
        out.append("  ".join(str(h).rjust(w) if i else str(h).ljust(w) for i, (h, w) in enumerate(zip(header, widths))))
        for r in rows:
            out.append("  ".join(str(c).rjust(w) if i else str(c).ljust(w) for i, (c, w) in enumerate(zip(r, widths))))
    return "\n".join(out)


def main(argv):
    markdown = "--markdown" in argv
    args = [a for a in argv if a != "--markdown"]
    if not args:
        print(__doc__)
        return 2
    context, runs, errors = load(args[0])
    memory_files = args[1:]

    def get(tool, case, field="cpu_ms"):
        r = runs.get((tool, case))
        return None if r is None else r.get(field)

    def ratio(a, b):
        return None if a is None or b is None or b == 0 else a / b

    cases = cases_in_order(runs)
    print("pmtok_bench on %s (%s CPUs @ %s MHz), load average %s" % (
        context.get("host_name", "?"), context.get("num_cpus", "?"), context.get("mhz_per_cpu", "?"),
        ", ".join("%.2f" % x for x in context.get("load_avg", []))))
    if "pmtok.git" in context:
        print("tree: %s" % context["pmtok.git"])
    print("bins: generated meshes %s, data/ and corpus %s; times are CPU ms per iteration\n" % (
        context.get("pmtok.generated_bins", "?"), context.get("pmtok.sample_bins", "?")))

    # ---- encode vs peers ----
    rows = []
    for c in cases:
        fast = get("encode_fast", c)
        if fast is None:
            continue
        ec, om, mo = get("cgal_edge_collapse", c), get("openmesh_decimater", c), get("meshopt_simplify", c)
        ecb = None if ec is None or get("build_cgal_mesh", c) is None else ec + get("build_cgal_mesh", c)
        rows.append([c, "%d" % get("encode_fast", c, "faces"), fmt_ms(fast),
                     "%.0f" % get("encode_fast", c, "ns_per_face"), fmt_ms(get("encode_cgal", c)),
                     fmt_ms(get("encode_reference", c)), fmt_ms(ec), fmt_ms(om), fmt_ms(mo), fmt_ratio(ratio(ec, fast)), fmt_ratio(ratio(ecb, fast)),
                     fmt_ratio(ratio(fast, mo)), fmt_ratio(ratio(om, fast))])
    print("Encode (pmtok: simplify + serialize from the prepared mesh) and the peers' simplification to exhaustion")
    print(table(["mesh", "faces", "fast ms", "fast ns/face", "pmtok-cgal ms", "pmtok-reference ms", "CGAL EC ms",
                 "OpenMesh ms",
                 "meshopt ms", "fast vs CGAL EC", "vs CGAL EC+build", "fast / meshopt", "fast vs OpenMesh"],
                rows, markdown))
    print("  fast vs X = X time / fast time (speed-up); fast / meshopt = slow-down; +build adds building"
          " CGAL's Surface_mesh, which pmtok's time includes\n")

    # ---- final faces ----
    rows = []
    for c in cases:
        if get("encode_fast", c) is None:
            continue
        rows.append([c] + ["%d" % v if v is not None else "-" for v in
                           (get(t, c, "final_faces") for t in
                            ["encode_fast", "encode_cgal", "encode_reference", "cgal_edge_collapse",
                             "openmesh_decimater", "meshopt_simplify"])])
    print("Faces left at exhaustion")
    print(table(["mesh", "fast", "pmtok-cgal", "pmtok-reference", "CGAL EC", "OpenMesh", "meshopt"], rows, markdown))
    print()

    # ---- stages ----
    rows = []
    for c in cases:
        fast = get("encode_fast", c)
        if fast is None:
            continue
        v, s = get("stage_validate", c), get("stage_serialize", c)
        rows.append([c, fmt_ms(fast), fmt_ms(s), "%.1f%%" % (100 * s / fast) if s else "-",
                     fmt_ms(get("build_cgal_mesh", c)), fmt_ms(get("build_openmesh", c)), fmt_ms(v)])
    print("Serialization's share of the encode, building the peers' structures, and check_oriented_manifold"
          " (prepare's validation; simplify no longer runs it)")
    print(table(["mesh", "encode_fast ms", "serialize ms", "share", "build CGAL ms", "build OpenMesh ms",
                 "check_oriented_manifold ms"], rows, markdown))
    print()

    # ---- scaling ----
    rows = []
    families = {}
    for c in cases:
        f = get("encode_fast", c, "faces")
        fam = "torus" if c.startswith("torus_") else ("ico" if re.match(r"ico\d", c) else None)
        if fam and f is not None:
            families.setdefault(fam, []).append((f, c))
    for fam, members in families.items():
        members.sort()
        small, large = members[0][1], members[-1][1]
        for tool in ["encode_fast", "encode_cgal", "cgal_edge_collapse", "openmesh_decimater", "meshopt_simplify",
                     "decode"]:
            field = "ns_per_token" if tool == "decode" else "ns_per_face"
            a, b = get(tool, small, field), get(tool, large, field)
            if a is None or b is None:
                continue
            rows.append([fam, tool, "%s (%d)" % (small, get(tool, small, "faces")), "%.0f" % a,
                         "%s (%d)" % (large, get(tool, large, "faces")), "%.0f" % b, fmt_ratio(b / a)])
            if tool != "encode_fast":
                continue
            # Its phases: which one grows (setup and serialization stream; the collapse loop does not).
            for label, phase, field in [("  setup", tool, "setup_ns_per_face"),
                                        ("  collapse loop", tool, "collapse_ns_per_face"),
                                        ("  serialize", "stage_serialize", "ns_per_face")]:
                pa, pb = get(phase, small, field), get(phase, large, field)
                if pa and pb:
                    rows.append([fam, label, small, "%.0f" % pa, large, "%.0f" % pb, fmt_ratio(pb / pa)])
    if rows:
        print("Per-face cost, smallest vs largest generated mesh (decode: ns per token)")
        print(table(["family", "benchmark", "small", "ns/face", "large", "ns/face", "large / small"], rows,
                    markdown))
        print()

    # ---- memory latency ----
    lat = sorted((get("memory_latency", c, "bytes"), c, get("memory_latency", c, "ns_per_load"))
                 for c in cases if get("memory_latency", c, "ns_per_load") is not None)
    if lat:
        base = lat[0][2]
        rows = [[c, "%.1f" % ns, fmt_ratio(ns / base)] for (_, c, ns) in lat]
        print("Dependent-load latency: one load's address is the last load's value, over a random cycle of"
              " cache lines in a block of the given size (the floor under per-face cost at scale)")
        print(table(["block", "ns per load", "vs smallest"], rows, markdown))
        print()

    # ---- decode and mask ----
    rows = []
    for c in cases:
        d = get("decode", c, "vsplits_per_s")
        if d is None:
            continue
        mk = get("mask", c, "ns_per_token")
        dt = get("decode", c, "ns_per_token")
        fd = get("feed", c, "ns_per_token")
        rows.append([c, "%d" % get("decode", c, "bins"), "%d" % get("decode", c, "vsplits"),
                     "%.2fM" % (d / 1e6), "%.0f" % dt, "%.0f" % fd if fd else "-", "%.0f" % mk if mk else "-",
                     "%.0f" % (mk - fd) if mk and fd else "-"])
    print("Decoding: pmtok::decode (whole sequence), Decoder::feed token by token, guided decoding"
          " (allowed(mask) + feed per token)")
    print(table(["mesh", "bins", "vsplits", "decode vsplits/s", "decode ns/token", "feed ns/token",
                 "mask+feed ns/token", "mask alone ns/token"], rows, markdown))
    print()

    # ---- mask by slot ----
    slot_fields = ["ns_M0", "ns_s.x", "ns_s.yz", "ns_l_r", "ns_t.x", "ns_t.y", "ns_t.z"]
    rows = []
    for c in cases:
        if get("mask_breakdown", c, "ns_s.x") is None:
            continue
        rows.append([c, "%d" % get("mask_breakdown", c, "bins")] +
                    ["%.0f" % get("mask_breakdown", c, f) if get("mask_breakdown", c, f) is not None else "-"
                     for f in slot_fields])
    if rows:
        print("allowed(mask) alone, ns per call by the token it precedes (diagnostic, timed per call)")
        print(table(["mesh", "bins", "M0", "s.x", "s.y / s.z", "l / r", "t.x", "t.y", "t.z"], rows, markdown))
        print()

    # ---- memory ----
    mem_rows = []
    for path in memory_files:
        try:
            text = open(path).read()
        except OSError:
            continue
        vals = dict(re.findall(r"^(\w+)\s+(.*)$", text, re.M))
        mesh = vals.get("mesh", path)
        heap = re.search(r"= ([\d.]+) B/face", vals.get("heap_peak", ""))
        rss = re.search(r"= ([\d.]+) B/face", vals.get("rss_peak", ""))
        mem_rows.append([mesh, vals.get("faces", "-"), heap.group(1) if heap else "-", rss.group(1) if rss else "-",
                         vals.get("encode_seconds", "-").split(" ")[0]])
    if mem_rows:
        print("Peak memory of one encode (above the prepared input)")
        print(table(["mesh", "faces", "heap B/face", "RSS B/face", "encode CPU s"], mem_rows, markdown))
        print()

    # ---- targets ----
    def verdict(ok):
        return "n/a" if ok is None else ("holds" if ok else "MISSED")

    targets = []
    for c in [x for x in cases if x.startswith("corpus")] + [x for x in cases if "100k" in x or "82k" in x]:
        fast, ec, mo = get("encode_fast", c), get("cgal_edge_collapse", c), get("meshopt_simplify", c)
        r1, r2 = ratio(ec, fast), ratio(fast, mo)
        targets.append(["fast >= 5x faster than CGAL EC on %s" % c, fmt_ratio(r1), verdict(None if r1 is None else r1 >= 5)])
        targets.append(["fast <= 3x meshopt on %s" % c, fmt_ratio(r2), verdict(None if r2 is None else r2 <= 3)])
    for fam, members in families.items():
        members.sort()
        if len(members) > 1 and members[-1][0] >= 900000:
            a, b = get("encode_fast", members[0][1], "ns_per_face"), get("encode_fast", members[-1][1], "ns_per_face")
            ma, mb = (get("meshopt_simplify", members[0][1], "ns_per_face"),
                      get("meshopt_simplify", members[-1][1], "ns_per_face"))
            peer = " (meshopt %s)" % fmt_ratio(mb / ma) if ma and mb else ""
            if a and b:
                targets.append(["per-face cost %s within 2x of %s" % (members[-1][1], members[0][1]),
                                fmt_ratio(b / a) + peer, verdict(b / a <= 2)])
    for c in cases:
        d = get("decode", c, "vsplits_per_s")
        if d is not None:
            targets.append(["decode >= 2M vsplits/s on %s" % c, "%.2fM" % (d / 1e6), verdict(d >= 2e6)])
    for c in cases:
        mk = get("mask", c, "ns_per_token")
        if mk is not None:
            targets.append(["mask <= 1 us/token on %s (bins %d)" % (c, get("mask", c, "bins")), "%.0f ns" % mk,
                            verdict(mk <= 1000)])
    for row in mem_rows:
        if row[2] != "-" and row[1] != "-" and int(row[1]) >= 900000:
            targets.append(["peak memory <= 600 B/face (%s, heap)" % row[0], row[2], verdict(float(row[2]) <= 600)])
    print("Targets")
    print(table(["target", "measured", "verdict"], targets, markdown))

    if errors:
        print("\nERRORS")
        for e in errors:
            print("  " + e)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
