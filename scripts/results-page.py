#!/usr/bin/env python3
"""Writes docs/results.md from `heed eval --json` reports.

Usage:
  scripts/results-page.py --out docs/results.md \
      --set "plain development set=devset-report.json" \
      --set "distraction development set=devset-distraction-report.json" \
      [--command "build/app/heed eval resources/devset --jobs 2 --json devset-report.json"] ...
      [--build COMMIT] [--ablation "trv=trv.json" ...]

Every figure on the page is computed from the reports given; the page says
which reports and commands made it, so it can be regenerated instead of
edited by hand.
"""

import argparse
import json
import os
import sys
import tempfile
from collections import OrderedDict


def load(path):
    try:
        with open(path, encoding="utf-8") as f:
            report = json.load(f)
    except OSError as e:
        sys.exit(f"results-page: {path}: {e.strerror}")
    except json.JSONDecodeError as e:
        sys.exit(f"results-page: {path}: not JSON ({e})")
    if not isinstance(report, dict) or not isinstance(report.get("scenarios"), list):
        sys.exit(f"results-page: {path}: not a `heed eval --json` report (no \"scenarios\" array)")
    return report


def task_of(name):
    return name.split("-", 1)[0]


def summarise(report):
    """Per task: correct, total, Table I error counts, question rates."""
    tasks = OrderedDict()
    for s in report["scenarios"]:
        t = tasks.setdefault(task_of(s["name"]), dict(correct=0, total=0, additional=0, confusing=0,
                                                      missing=0, registration=0, failed=0,
                                                      asked_wrong=0, asked_right=0, wall_s=0.0))
        t["total"] += 1
        t["correct"] += 1 if s.get("correct") else 0
        errors = s.get("errors", {})
        for key in ("additional", "confusing", "missing", "registration"):
            t[key] += int(errors.get(key, 0))
        t["failed"] += 1 if s.get("failure") else 0
        asked = bool(s.get("questions"))
        if s.get("correct"):
            t["asked_right"] += 1 if asked else 0
        else:
            t["asked_wrong"] += 1 if asked else 0
        t["wall_s"] += float(s.get("wall_s", 0))
    return tasks


def rate(k, n):
    return f"{k} of {n}"


def set_section(label, path, report):
    lines = [f"## {label}", "", f"Report: `{os.path.basename(path)}`"
             + (f", ablation `{report['ablation']}`" if report.get("ablation") else "") + ".", ""]
    lines += ["| task | correct | additional | confusing | missing | registration errors |"
              " asked on wrong | asked on right |",
              "|---|---|---|---|---|---|---|---|"]
    for task, t in summarise(report).items():
        wrong = t["total"] - t["correct"]
        lines.append(f"| {task} | **{rate(t['correct'], t['total'])}** | {t['additional']} | "
                     f"{t['confusing']} | {t['missing']} | {t['registration']} | "
                     f"{rate(t['asked_wrong'], wrong)} | {rate(t['asked_right'], t['correct'])} |")
    lines.append("")
    wrong = [s for s in report["scenarios"] if not s.get("correct")]
    if wrong:
        lines += ["Wrong demonstrations (recognised script; expected; questions asked):", ""]
        for s in wrong:
            rec = " ".join(s.get("recognized", []))
            exp = " ".join(s.get("expected", []))
            line = f"- `{s['name']}`: `{rec}`"
            if s.get("registered") != s.get("expected_registered"):
                line += f" registered {s.get('registered')} (expected {s.get('expected_registered')})"
            line += f"; expected `{exp}`"
            if s.get("failure"):
                line += f"; the run failed: {s['failure']}"
            qs = s.get("questions") or []
            line += f"; {len(qs)} question(s)" if qs else "; no question"
            lines.append(line)
            for q in qs:
                lines.append(f"  - {q}")
        lines.append("")
    else:
        lines += ["Every demonstration in the report is right.", ""]
    return lines


def ablation_section(base_label, base, ablations):
    lines = ["## Ablations", "",
             "Each row is the same demonstrations recognised again from their recorded traces "
             "(`heed eval SET --replay-dir TRACES --ablate NAME`) with one mechanism switched off "
             "(docs/evaluation.md says what each name turns off).", ""]
    tasks = list(summarise(base).keys())
    lines.append("| --ablate | " + " | ".join(tasks) + " |")
    lines.append("|---|" + "---|" * len(tasks))
    rows = [("none", base)] + ablations
    for name, report in rows:
        summary = summarise(report)
        cells = [rate(summary[t]["correct"], summary[t]["total"]) if t in summary else "-" for t in tasks]
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    lines.append("")
    return lines


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", required=True, help="the page to write (atomically)")
    parser.add_argument("--set", action="append", default=[], metavar="LABEL=REPORT",
                        help="a set's report, in the order the page shows them")
    parser.add_argument("--ablation", action="append", default=[], metavar="NAME=REPORT",
                        help="a replayed ablation of the first set's demonstrations")
    parser.add_argument("--command", action="append", default=[],
                        help="a command that made the reports, shown on the page")
    parser.add_argument("--build", default="", help="the commit the reports were made with")
    args = parser.parse_args()
    if not args.set:
        parser.error("give at least one --set LABEL=REPORT")

    sets = []
    for item in args.set + args.ablation:
        if "=" not in item:
            parser.error(f"{item!r}: expected LABEL=REPORT")
    for item in args.set:
        label, path = item.split("=", 1)
        sets.append((label, path, load(path)))
    ablations = [(name, load(path)) for name, path in (a.split("=", 1) for a in args.ablation)]

    lines = ["# Results", "",
             "This page is generated by `scripts/results-page.py` from `heed eval --json` reports; "
             "regenerate it, do not edit it. A demonstration is right when its recognised script "
             "equals `expected.actions` exactly and its registered blocks equal "
             "`expected.registered` (docs/evaluation.md).", ""]
    if args.build:
        lines += [f"Build: `{args.build}`.", ""]
    if args.command:
        lines += ["Made with:", "", "```"] + args.command + ["```", ""]
    for label, path, report in sets:
        lines += set_section(label, path, report)
    if ablations:
        lines += ablation_section(sets[0][0], sets[0][2], ablations)

    out_dir = os.path.dirname(os.path.abspath(args.out))
    fd, tmp = tempfile.mkstemp(prefix=".results-", dir=out_dir)
    with os.fdopen(fd, "w", encoding="utf-8") as f:
        f.write("\n".join(lines).rstrip() + "\n")
    os.replace(tmp, args.out)
    print(f"results-page: wrote {args.out} from {len(sets) + len(ablations)} report(s)")


if __name__ == "__main__":
    main()
