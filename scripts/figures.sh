#!/usr/bin/env bash
# Regenerate the figures of docs/figures/ and the curves of data/ from the commands
# listed in docs/validation.md (section Figures), then copy each output into place.
#
#   bash scripts/figures.sh               the short ones: pi3_184 line_ab viewer
#   bash scripts/figures.sh NAME...       the named ones, in the order given below
#   bash scripts/figures.sh all           every figure (about 70 minutes on 2 cores)
#   bash scripts/figures.sh --list        the names, with what each makes and how long
#
# Runs go to out/figures/NAME (FIGURES_OUT overrides out/figures), each started from an
# empty directory (a sweep would otherwise resume). Each copied file is reported as
# "unchanged" or "changed" against the committed one: runs are deterministic, so a
# changed figure means changed numerics or plotting. Look at every changed picture.
set -euo pipefail
cd "$(dirname "$0")/.."

# name | made files | approximate time on the 2-core machine
TARGETS=(
  "curve0|data/coiling_pi3_0.csv data/coiling_pi3_0.png|~7 min"
  "curve184|data/coiling_pi3_184.csv data/coiling_pi3_184.png|~5 min"
  "curve184_670|data/coiling_pi3_184_pi1_670.csv data/coiling_pi3_184_pi1_670.png|~5 min"
  "validation|docs/figures/validation_pi3_0.png docs/figures/validation_pi3_184.png|~4 min"
  "pi3_0|docs/figures/phase_diagram_pi3_0.png docs/figures/trace_*.png|~25 min"
  "pi3_184|docs/figures/phase_diagram_pi3_184.png|~1 min"
  "line_ab|docs/figures/line_ab_portrait.png|~30 s"
  "viewer|docs/figures/viewer.png (needs chromium and npm: scripts/test_viewer.sh)|~1 min"
)
SHORT=(pi3_184 line_ab viewer)
OUT=${FIGURES_OUT:-out/figures}
STITCH=target/release/stitch

names() { for t in "${TARGETS[@]}"; do echo "${t%%|*}"; done; }

if [ "${1:-}" = "--list" ]; then
  for t in "${TARGETS[@]}"; do
    IFS='|' read -r n files time <<<"$t"
    printf '%-9s %-8s %s\n' "$n" "$time" "$files"
  done
  exit 0
fi

if [ $# -eq 0 ]; then
  wanted=("${SHORT[@]}")
elif [ "$1" = "all" ]; then
  mapfile -t wanted < <(names)
else
  wanted=("$@")
  for w in "${wanted[@]}"; do
    names | grep -qx -- "$w" || { echo "figures.sh: unknown figure '$w' (known: $(names | tr '\n' ' '))" >&2; exit 2; }
  done
fi

# Copy $1 to $2, saying whether the committed file changed.
place() {
  local from=$1 to=$2 state
  test -s "$from" || { echo "figures.sh: $from was not written" >&2; exit 1; }
  if [ -f "$to" ] && cmp -s "$from" "$to"; then state=unchanged; else state=changed; fi
  cp "$from" "$to"
  echo "  $to ($state)"
}

# Start a figure's run directory afresh and echo its path.
fresh() {
  local d=$OUT/$1
  rm -rf "$d"
  mkdir -p "$OUT"
  echo "$d"
}

run() {
  echo "+ $*"
  "$@"
}

fig_curve0() {
  local d; d=$(fresh curve0)
  run "$STITCH" coil --pi3 0 --from 0.3 --to 3.0 --branches sequential --out "$d"
  place "$d/coiling.csv" data/coiling_pi3_0.csv
  place "$d/coiling.png" data/coiling_pi3_0.png
}

fig_curve184() {
  local d; d=$(fresh curve184)
  run "$STITCH" coil --pi3 1.84 --from 0.35 --to 2.5 --out "$d"
  place "$d/coiling.csv" data/coiling_pi3_184.csv
  place "$d/coiling.png" data/coiling_pi3_184.png
}

fig_validation() {
  local d; d=$(fresh validation)
  # The ramps of data/ against the continuation (the figure does not depend on the
  # DVT sequence, which --no-sequence skips).
  run "$STITCH" validate --pi3 0 --no-sequence --quiet --out "$d/pi3_0"
  place "$d/pi3_0/validation.png" docs/figures/validation_pi3_0.png
  run "$STITCH" validate --pi3 1.84 --no-sequence --quiet --out "$d/pi3_184"
  place "$d/pi3_184/validation.png" docs/figures/validation_pi3_184.png
}

fig_curve184_670() {
  local d; d=$(fresh curve184_670)
  run "$STITCH" coil --pi3 1.84 --pi1 670 --from 0.35 --to 2.5 --out "$d"
  place "$d/coiling.csv" data/coiling_pi3_184_pi1_670.csv
  place "$d/coiling.png" data/coiling_pi3_184_pi1_670.png
}

fig_pi3_0() {
  local d; d=$(fresh pi3_0)
  run "$STITCH" sweep sweeps/pi3_0.toml --out "$d" --jobs 2
  run "$STITCH" phase-diagram "$d"
  place "$d/phase_diagram.png" docs/figures/phase_diagram_pi3_0.png
  local f
  for f in "$d"/examples/*.png; do
    place "$f" "docs/figures/trace_$(basename "$f")"
  done
}

fig_pi3_184() {
  local d; d=$(fresh pi3_184)
  run "$STITCH" sweep sweeps/pi3_184.toml --out "$d" --jobs 2
  run "$STITCH" phase-diagram "$d"
  place "$d/phase_diagram.png" docs/figures/phase_diagram_pi3_184.png
}

fig_line_ab() {
  local d; d=$(fresh line_ab)
  run "$STITCH" line-ab --out "$d" --coiling data/coiling_pi3_0.csv
  place "$d/ramp/portrait.png" docs/figures/line_ab_portrait.png
}

fig_viewer() {
  local d; d=$(fresh viewer)
  echo "+ VIEWER_SHOTS=$d bash scripts/test_viewer.sh"
  VIEWER_SHOTS=$PWD/$d bash scripts/test_viewer.sh
  place "$d/viewer.png" docs/figures/viewer.png
}

echo "+ cargo build --release --bin stitch"
cargo build --release --quiet --bin stitch
# In the order of TARGETS, whatever the order asked: the curves come first, since the
# sweeps and line AB classify with the curves of data/.
for n in $(names); do
  for w in "${wanted[@]}"; do
    if [ "$n" = "$w" ]; then
      echo "== $n"
      start=$SECONDS
      "fig_$n"
      echo "   $n: $((SECONDS - start)) s"
      break
    fi
  done
done
