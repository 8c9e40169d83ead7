#!/usr/bin/env python3
"""The paper's Table-4/5 experiment on phantom pairs (docs/resection.md
"Session 10: Table 4 on phantom pairs").

For every phantom seed: the demo case with its venous trees (`phantom
--output-portal-veins --output-hepatic-veins`), its hepatectomy plan
(`resection`: LHV ... RPV on the surface) and its 12k-vertex surface
(`surface --vertices 12000`). For every ordered pair A <- B and every
landmark variant: the hepatectomy-11 landmarks on both livers (`landmarks
--frame-with OTHER`, with `--paths` and a variant template for the path
rules), then B's paths projected onto A and compared with A's own (`project
--source-curves`, all 11 landmarks and the paper's 5: 1, 2, 3, 4, 10).

Variants (the rules of landmarks 3-5, 7-9; 10/11 are the portal paths'
concave points in every path variant, PathLandmarks.h):
  proposals - no plan: every landmark from the surface alone;
  ends      - session 9: each hepatic-vein path's superior / inferior end;
  crossing  - where each hepatic-vein path meets the portal path (LHV x LPV,
              MHV x RPV, RHV x RPV), anterior / posterior;
  outline   - where each hepatic-vein path crosses the anterior view's
              outline, superior / inferior;
  mixed     - 3, 5, 8 as crossing (anterior), 4, 7, 9 as outline (inferior);
  builtin   - the built-in template as it is.

Writes OUT/pairs.csv (one row per pair, variant, subset, path), OUT/table.md
(mean over pairs of each statistic, per path, next to the paper's Tables 4
and 5) and OUT/figure10.svg (mean with min-max per path and variant, the
paper's Figure 10). Re-running reuses what exists (delete OUT to start over).

  scripts/table4-phantom-pairs.py --bin build/bin --out /tmp/table4 --seeds 1,2,5
"""
import argparse
import csv
import itertools
import json
import os
import statistics
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

HERE = os.path.dirname(os.path.abspath(__file__))
TEMPLATE = os.path.join(HERE, "..", "resources", "landmarks", "hepatectomy-11.landmarks.json")
PATHS = ["LHV", "MHV", "RHV", "LPV", "RPV"]
SUBSETS = {"all": "all", "5": "1,2,3,4,10"}
# The paper's Tables 4 (11 landmarks) and 5 (5 landmarks): mean (max) mm.
PAPER = {"all": {"LHV": (13.03, 33.12), "MHV": (18.52, 38.53), "RHV": (30.77, 72.77), "LPV": (13.09, 24.10),
                 "RPV": (40.55, 62.12), "average": (23.19, 46.13)},
         "5": {"LHV": (4.05, 7.85), "MHV": (21.54, 39.18), "RHV": (16.94, 31.27), "LPV": (1.94, 5.13),
               "RPV": (40.92, 85.42), "average": (17.07, 33.71)}}
HV = {"3": ("LHV", "LPV", 0), "4": ("LHV", "LPV", 1), "5": ("MHV", "RPV", 0), "7": ("MHV", "RPV", 1),
      "8": ("RHV", "RPV", 0), "9": ("RHV", "RPV", 1)}


def rule(variant, label):
    path, portal, second = HV[label]
    if variant == "ends":
        return {"path": path, "at": ["superior", "inferior"][second]}
    if variant == "crossing":
        return {"path": path, "at": "crossing", "with": portal, "side": ["anterior", "posterior"][second]}
    if variant == "outline":
        return {"path": path, "at": "outline", "side": ["superior", "inferior"][second]}
    if variant == "mixed":  # in front where the portal path meets it, below at the inferior border
        return rule("crossing", label) if second == 0 else rule("outline", label)
    raise ValueError(variant)


def template_file(out, variant):
    if variant in ("proposals", "builtin"):
        return "hepatectomy-11"
    t = json.load(open(TEMPLATE))
    for lm in t["landmarks"]:
        if lm["label"] in HV:
            lm["fromPath"] = rule(variant, lm["label"])
    path = os.path.join(out, "templates", variant + ".landmarks.json")
    os.makedirs(os.path.dirname(path), exist_ok=True)
    json.dump(t, open(path, "w"), indent=1)
    return path


class Failed(Exception):
    pass


def run(cmd, log):
    if os.path.exists(log + ".ok"):
        return
    with open(log, "w") as f:
        r = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT)
    if r.returncode != 0:
        raise Failed("failed (%d): %s\n  %s" % (r.returncode, " ".join(cmd), open(log).read().strip()[-400:]))
    open(log + ".ok", "w").close()


def merge_curves(files, out):
    """One .mrk.json holding every curve (project reads one file per side)."""
    merged = None
    for f in files:
        d = json.load(open(f))
        if merged is None:
            merged = d
        else:
            merged["markups"].extend(d["markups"])
    json.dump(merged, open(out, "w"))


def prepare_seed(cli, out, seed):
    d = os.path.join(out, "seed%d" % seed)
    os.makedirs(os.path.join(d, "plan"), exist_ok=True)
    run([cli, "phantom", "--seed", str(seed), "--output-ct", d + "/ct.nrrd", "--output-label", d + "/liver.seg.nrrd",
         "--output-portal-veins", d + "/portal.seg.nrrd", "--output-hepatic-veins", d + "/hepatic.seg.nrrd", "--quiet"],
        d + "/phantom.log")
    run([cli, "resection", "--liver", d + "/liver.seg.nrrd", "--portal-veins", d + "/portal.seg.nrrd",
         "--hepatic-veins", d + "/hepatic.seg.nrrd", "--output-dir", d + "/plan", "--json", d + "/plan.json",
         "--quiet"], d + "/resection.log")
    run([cli, "surface", "--input", d + "/liver.seg.nrrd", "--output", d + "/liver12k.vtk", "--vertices", "12000",
         "--json", d + "/surface.json", "--quiet"], d + "/surface.log")
    files = [os.path.join(d, "plan", p + ".mrk.json") for p in PATHS if os.path.exists(os.path.join(d, "plan", p + ".mrk.json"))]
    merge_curves(files, d + "/paths.mrk.json")
    return d


def landmarks(cli, out, variant, a, b):
    """Landmarks of seed a, framed with seed b, for the variant."""
    da, db = os.path.join(out, "seed%d" % a), os.path.join(out, "seed%d" % b)
    d = os.path.join(out, "landmarks", variant)
    os.makedirs(d, exist_ok=True)
    lm = os.path.join(d, "%d_with_%d.mrk.json" % (a, b))
    cmd = [cli, "landmarks", "--mesh", da + "/liver12k.vtk", "--output", lm, "--frame-with", db + "/liver12k.vtk",
           "--template", template_file(out, variant), "--json", lm.replace(".mrk.json", ".json"), "--quiet"]
    if variant != "proposals":
        cmd += ["--paths", da + "/paths.mrk.json"]
    run(cmd, lm.replace(".mrk.json", ".log"))
    return lm


def project(cli, out, variant, a, b, chart):
    """B's paths onto A (A is the source, registered onto B), both subsets."""
    da, db = os.path.join(out, "seed%d" % a), os.path.join(out, "seed%d" % b)
    d = os.path.join(out, "project", variant)
    os.makedirs(d, exist_ok=True)
    stem = os.path.join(d, "%d_from_%d" % (a, b))
    cmd = [cli, "project", "--source", da + "/liver12k.vtk", "--source-landmarks", landmarks(cli, out, variant, a, b),
           "--target", db + "/liver12k.vtk", "--target-landmarks", landmarks(cli, out, variant, b, a),
           "--target-curves", db + "/paths.mrk.json", "--output", stem + ".mrk.json",
           "--source-curves", da + "/paths.mrk.json", "--json", stem + ".json", "--quiet"]
    for s in SUBSETS.values():
        cmd += ["--landmark-subset", s]
    if chart:
        cmd += ["--chart", stem + ".svg"]
    try:
        run(cmd, stem + ".log")
    except Failed as e:  # e.g. two landmarks on one vertex: the projection refuses them
        open(stem + ".failed", "w").write(str(e) + "\n")
        print(e, file=sys.stderr)
    return stem + ".json"


def rows_of(report_file, variant, a, b):
    r = json.load(open(report_file))
    subsets = r.get("subsets", {})
    for key, name in SUBSETS.items():
        s = subsets.get(name)
        if s is None:
            continue
        for path, st in s["curves"].items():
            yield {"source": a, "target": b, "variant": variant, "subset": key, "path": path, **st}
        yield {"source": a, "target": b, "variant": variant, "subset": key, "path": "average", **s["average"]}


def table(rows, variants):
    lines = ["Mean over the pairs of each statistic (mm): mean (max); n = pairs with that path on both livers.", ""]
    cols = PATHS + ["average"]
    lines.append("| landmarks | subset | " + " | ".join(cols) + " | median of the pair averages |")
    lines.append("|---|---|" + "---|" * (len(cols) + 1))
    for key in SUBSETS:
        paper = PAPER[key]
        lines.append("| paper (one pair) | %s | " % key + " | ".join("%.1f (%.1f)" % paper[c] for c in cols) + " | |")
        for v in variants:
            cells = []
            for c in cols:
                sel = [r for r in rows if r["variant"] == v and r["subset"] == key and r["path"] == c]
                if not sel:
                    cells.append("—")
                    continue
                cells.append("%.1f (%.1f) n=%d" % (statistics.mean(r["mean"] for r in sel),
                                                   statistics.mean(r["max"] for r in sel), len(sel)))
            avg = [r["mean"] for r in rows if r["variant"] == v and r["subset"] == key and r["path"] == "average"]
            cells.append("%.1f" % statistics.median(avg) if avg else "—")
            lines.append("| %s | %s | " % (v, key) + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def figure10(rows, variants, path_svg):
    """Bars of the mean distance with min-max whiskers, per path, one group
    per variant and subset (the paper's Figure 10 compares 11 and 5)."""
    groups = [(v, k) for k in SUBSETS for v in variants]
    cols = PATHS + ["average"]
    colours = ["#4e79a7", "#f28e2b", "#59a14f", "#e15759", "#76b7b2", "#b07aa1"]
    W, H, left, top, bottom = 980, 420, 60, 40, 60
    top_val = max([r["max"] for r in rows] + [1])
    scale = (H - top - bottom) / top_val
    gw = (W - left - 20) / len(groups)
    bw = gw / (len(cols) + 1)
    out = ['<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" font-family="sans-serif" font-size="11">' % (W, H),
           '<rect width="100%" height="100%" fill="white"/>',
           '<text x="%d" y="20" font-size="14">Projected vs own resection paths, phantom pairs: mean over pairs '
           '(bar: mean distance, whisker: mean min to mean max), mm</text>' % left]
    for t in range(0, int(top_val) + 1, 10):
        y = H - bottom - t * scale
        out.append('<line x1="%d" x2="%d" y1="%.1f" y2="%.1f" stroke="#ddd"/>' % (left, W - 20, y, y))
        out.append('<text x="%d" y="%.1f" text-anchor="end">%d</text>' % (left - 4, y + 4, t))
    for g, (v, k) in enumerate(groups):
        x0 = left + g * gw
        for c, name in enumerate(cols):
            sel = [r for r in rows if r["variant"] == v and r["subset"] == k and r["path"] == name]
            if not sel:
                continue
            mean = statistics.mean(r["mean"] for r in sel)
            lo, hi = statistics.mean(r["min"] for r in sel), statistics.mean(r["max"] for r in sel)
            x = x0 + (c + 0.5) * bw
            out.append('<rect x="%.1f" y="%.1f" width="%.1f" height="%.1f" fill="%s"/>' %
                       (x, H - bottom - mean * scale, bw * 0.9, mean * scale, colours[c]))
            xm = x + bw * 0.45
            out.append('<line x1="%.1f" x2="%.1f" y1="%.1f" y2="%.1f" stroke="black"/>' %
                       (xm, xm, H - bottom - lo * scale, H - bottom - hi * scale))
        out.append('<text x="%.1f" y="%d" text-anchor="middle">%s</text>' % (x0 + gw / 2, H - bottom + 16, v))
        out.append('<text x="%.1f" y="%d" text-anchor="middle">%s</text>' %
                   (x0 + gw / 2, H - bottom + 30, "11 landmarks" if k == "all" else "1,2,3,4,10"))
    for c, name in enumerate(cols):
        out.append('<rect x="%d" y="%d" width="10" height="10" fill="%s"/><text x="%d" y="%d">%s</text>' %
                   (left + c * 80, H - 18, colours[c], left + c * 80 + 14, H - 9, name))
    out.append("</svg>")
    open(path_svg, "w").write("\n".join(out) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", required=True, help="folder with hepatica-cli")
    ap.add_argument("--out", required=True)
    ap.add_argument("--seeds", default="1,2,5", help="seeds 3, 4 and 6 do not plan (their hepatic veins are not named)")
    ap.add_argument("--variants", default="proposals,ends,crossing,outline,mixed")
    ap.add_argument("--jobs", type=int, default=1, help="project runs at once")
    ap.add_argument("--report-only", action="store_true",
                    help="run nothing: tabulate the pairs whose every variant has finished")
    args = ap.parse_args()
    cli = os.path.join(args.bin, "hepatica-cli")
    seeds = [int(s) for s in args.seeds.split(",")]
    variants = args.variants.split(",")
    os.makedirs(args.out, exist_ok=True)
    if args.report_only:
        return report(args.out, seeds, variants)
    usable = []
    for s in seeds:
        try:
            prepare_seed(cli, args.out, s)
            usable.append(s)
        except Failed as e:  # e.g. a phantom whose hepatic veins the plan cannot name
            print("seed %d left out: %s" % (s, e), file=sys.stderr)
    seeds = usable
    # Pairs of the first seeds first, every variant of a pair together: a run
    # cut short still compares the variants on the same pairs.
    pairs = sorted(itertools.permutations(seeds, 2), key=lambda p: max(seeds.index(p[0]), seeds.index(p[1])))
    jobs = [(v, a, b) for a, b in pairs for v in variants]
    # landmarks first (serially: each is written once and read by several projections)
    for v, a, b in jobs:
        landmarks(cli, args.out, v, a, b)
    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        list(pool.map(lambda j: project(cli, args.out, j[0], j[1], j[2], (j[1], j[2]) == pairs[0]), jobs))
    report(args.out, seeds, variants)


def report(out, seeds, variants):
    """Tables and chart over the pairs whose every variant has a report."""
    stem = lambda v, a, b: os.path.join(out, "project", v, "%d_from_%d" % (a, b))
    ok = lambda v, a, b: os.path.exists(stem(v, a, b) + ".log.ok")
    failed = lambda v, a, b: os.path.exists(stem(v, a, b) + ".failed")
    pairs = [(a, b) for a, b in itertools.permutations(seeds, 2)
             if all(ok(v, a, b) or failed(v, a, b) for v in variants)]
    rows = [r for a, b in pairs for v in variants if ok(v, a, b)
            for r in rows_of(stem(v, a, b) + ".json", v, a, b)]
    refused = {v: ["%d<-%d" % (a, b) for a, b in pairs if failed(v, a, b)] for v in variants}
    args = argparse.Namespace(out=out)
    keys = ["source", "target", "variant", "subset", "path", "max", "min", "mean", "rms"]
    with open(os.path.join(args.out, "pairs.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    text = "%d ordered pairs (source <- target): %s\n\n" % (len(pairs), " ".join("%d<-%d" % p for p in pairs))
    for v, which in refused.items():
        if which:
            text += "%s: projection refused on %s (see project/%s/*.failed)\n" % (v, " ".join(which), v)
    text += "\n" + table(rows, variants)
    open(os.path.join(args.out, "table.md"), "w").write(text)
    figure10(rows, variants, os.path.join(args.out, "figure10.svg"))
    print(text)


if __name__ == "__main__":
    main()
