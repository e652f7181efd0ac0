#!/usr/bin/env bash
# Plots the Task Relevance Value (eq. 1) of every block over a demonstration,
# like the paper's figures, from a trace written by
#   heed recognize SCENARIO --json OUT --trace TRACE.json
# usage: scripts/plot-trv.sh TRACE.json OUT.png [TITLE] [THRESHOLD]
# Needs gnuplot (Debian package gnuplot-nox) and python3; a documentation
# tool, not part of the build.
set -euo pipefail
trace=$1 out=$2 title=${3:-"TRV per block"} threshold=${4:-10}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
python3 - "$trace" "$tmp" <<'PY'
import json, sys
frames = json.load(open(sys.argv[1]))["frames"]
ids = sorted({int(k) for f in frames for k in f["relevance"]["trv"]})
with open(sys.argv[2] + "/trv.dat", "w") as out:
    out.write("t " + " ".join("block%d" % i for i in ids) + "\n")
    for f in frames:
        trv = f["relevance"]["trv"]
        out.write("%.3f " % f["t"] + " ".join("%.3f" % trv.get(str(i), 0.0) for i in ids) + "\n")
reg = [(e["t_s"], e["block"]) for f in frames for e in f["relevance"].get("new_registrations", [])]
with open(sys.argv[2] + "/reg.dat", "w") as out:
    for t, b in reg:
        out.write("%.3f %d\n" % (t, b))
with open(sys.argv[2] + "/ncols", "w") as out:
    out.write(str(len(ids) + 1))
PY
ncols=$(cat "$tmp/ncols")
gnuplot <<GP
set terminal pngcairo size 1000,420 font "DejaVu Sans,11"
set output "$out"
set title "$title"
set xlabel "time (s)"
set ylabel "TRV, eq. (1)"
set key outside right top
set grid
set datafile columnheaders
set arrow from graph 0, first $threshold to graph 1, first $threshold nohead dt 2 lc rgb "gray30"
set label "relevance threshold" at graph 0.01, first $threshold offset 0,0.7 tc rgb "gray30"
plot for [c=2:$ncols] "$tmp/trv.dat" using 1:c with lines lw 2 title columnheader(c)
GP
echo "wrote $out"
