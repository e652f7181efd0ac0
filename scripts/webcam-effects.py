#!/usr/bin/env python3
"""Per-effect figures of the webcam development set from a `heed eval --json`
report (docs/webcam.md): for each variant of scripts/webcam-devset.py (the
part of the scenario name after "-webcam-"; the base demonstrations
themselves are "none"), how many demonstrations were right and asked, and
perception against the simulator's truth (the report's "perception": the
median over the demonstrations of each one's median error, and the largest
of their 95th percentiles, for blocks nobody touched and blocks held or sliding from a bump).

Usage: scripts/webcam-effects.py REPORT.json [--markdown]
"""
import argparse
import json
import statistics
import sys

ORDER = ["none", "mjpeg", "h264", "rolling", "exposure", "flicker", "optics", "unsync", "all",
         "all-bump-left", "all-bump-right", "all-light"]


def effect_of(name):
    return name.split("-webcam-", 1)[1] if "-webcam-" in name else "none"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("report")
    parser.add_argument("--markdown", action="store_true", help="a Markdown table instead of plain text")
    args = parser.parse_args()
    try:
        with open(args.report, encoding="utf-8") as f:
            report = json.load(f)
        scenarios = report["scenarios"]
    except (OSError, ValueError, KeyError, TypeError) as e:
        sys.exit(f"webcam-effects: {args.report}: not a `heed eval --json` report ({e})")
    groups = {}
    for s in scenarios:
        groups.setdefault(effect_of(s["name"]), []).append(s)
    header = ["effect", "demos", "right", "asked (wrong/right)", "untouched median mm", "untouched p95 mm",
              "moving median mm", "moving p95 mm", "current estimates"]
    rows = []
    for effect in sorted(groups, key=lambda e: (ORDER.index(e) if e in ORDER else len(ORDER), e)):
        demos = groups[effect]
        right = sum(1 for s in demos if s.get("correct"))
        asked_wrong = sum(1 for s in demos if s.get("asked") and not s.get("correct"))
        asked_right = sum(1 for s in demos if s.get("asked") and s.get("correct"))
        failed = sum(1 for s in demos if s.get("failure"))
        measured = [s["perception"] for s in demos if s.get("perception")]

        def med(group, key):
            values = [p[group][key] for p in measured if p[group]["samples"] > 0]
            return f"{statistics.median(values):.1f}" if values else "-"

        def worst(group, key):
            values = [p[group][key] for p in measured if p[group]["samples"] > 0]
            return f"{max(values):.1f}" if values else "-"

        current = [p["current_fraction"] for p in measured]
        rows.append([effect, str(len(demos)), f"{right}" + (f" ({failed} failed)" if failed else ""),
                     f"{asked_wrong}/{len(demos) - right}, {asked_right}/{right}",
                     med("untouched", "median_mm"), worst("untouched", "p95_mm"),
                     med("moving", "median_mm"), worst("moving", "p95_mm"),
                     f"{statistics.median(current):.3f}" if current else "-"])
    print_table(header, rows, args.markdown)
    # Each knocked camera: when perception saw it move and re-registered it,
    # and the untouched blocks outside the knock and the second after it.
    knock_header = ["demonstration", "camera", "knock s", "seen moving after s", "re-registered after its end s",
                    "untouched outside p95 mm", "right"]
    knock_rows = []
    for s in scenarios:
        p = s.get("perception") or {}
        for k in p.get("knocks", []):
            seen = k["seen_moving_s"]
            rereg = k["reregistered_s"]
            outside = p.get("untouched_outside_knocks", {})
            knock_rows.append([s["name"], "left" if k["camera"] == 0 else "right",
                               f"{k['begin_s']:.2f}-{k['end_s']:.2f}",
                               "never" if seen is None else f"{seen - k['begin_s']:.2f}",
                               "never" if rereg is None else f"{rereg - k['end_s']:.2f}",
                               f"{outside['p95_mm']:.1f}" if outside.get("samples") else "-",
                               "yes" if s.get("correct") else "no"])
    if knock_rows:
        print()
        print_table(knock_header, knock_rows, args.markdown)


def print_table(header, rows, markdown):
    if markdown:
        print("| " + " | ".join(header) + " |")
        print("|" + "---|" * len(header))
        for r in rows:
            print("| " + " | ".join(r) + " |")
    else:
        widths = [max(len(h), *(len(r[i]) for r in rows)) for i, h in enumerate(header)]
        print("  ".join(h.ljust(w) for h, w in zip(header, widths)))
        for r in rows:
            print("  ".join(c.ljust(w) for c, w in zip(r, widths)))


if __name__ == "__main__":
    main()
