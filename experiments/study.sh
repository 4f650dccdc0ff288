#!/bin/bash
# The reference study of docs/study.md: runs experiments/study.yaml with herd sweep and draws its
# figures into docs/img/study/, printing every command it runs and the wall time it took.
#
# Usage: experiments/study.sh [OUT_DIR]      (from the repository's root; default runs/study)
set -eu
out=${1:-runs/study}
herd=${HERD:-./build/bin/herd}
plot="/usr/bin/python3 scripts/plot_sweep.py"
img=docs/img/study
mkdir -p "$img"
say() { echo "+ $*" >&2; "$@"; }

start=$(date +%s.%N)
say "$herd" sweep experiments/study.yaml --out "$out" --jobs "${JOBS:-2}"
end=$(date +%s.%N)
echo "study: $(($(wc -l < "$out/results.csv") - 1)) runs, wall time $(echo "$end - $start" | bc) s" >&2

for y in time_to_goal max_distortion success_rate; do
  say $plot "$out" --x delay_ms --y "$y" --hue qos --where loss=0 --out "$img/${y}_vs_delay.png"
  say $plot "$out" --x loss --y "$y" --hue qos --where delay_ms=0 --out "$img/${y}_vs_loss.png"
  for q in reliable best_effort; do
    say $plot "$out" --x delay_ms --y "$y" --hue loss --where qos=$q --out "$img/${y}_vs_delay_and_loss_$q.png"
  done
done
cp "$out/table.md" "$img/table.md"
