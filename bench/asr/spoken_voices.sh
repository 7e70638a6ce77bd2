#!/bin/bash
# The spoken figure per voice group (issue 18 / 17: voices not tuned on), on the authoring half of a
# corpus, without the script's own examples. The tune voices may be tuned on; the measure-only voices
# are only ever measured (never choose a setting on them). en-gb-x-gbcwmd is a held-out session's
# voice: it is in neither group.
#
#   bench/asr/spoken_voices.sh [--every N] [--group tune|measure|both] [--out DIR] [-- EVAL-DIALOGUE ARGS...]
#
# --every N keeps every Nth authoring question (exploring: spoken runs take about 1.5 s a question and
# voice on an idle core); the rest goes to `dubravka eval-dialogue` (e.g. --asr-option NAME=VALUE;
# DUBRAVKA_PS_ARGS in the environment adds pocketsphinx options). Groups run side by side, under nice.
set -euo pipefail
cd "$(dirname "$0")/../.."
TUNE="en-029+f4,en-gb-x-rp+f3,en+m3,en-us"
MEASURE="en-us-nyc,en-gb-scotland+f4,en-us+m5,en-gb-x-gbclan+f2"
corpus=tests/data/visitor_dev.tsv every=1 group=both out=build/spoken_voices bin=build/ci/app/dubravka
while [[ $# -gt 0 ]]; do
  case "$1" in
    --every) every=$2; shift 2 ;;
    --group) group=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --corpus) corpus=$2; shift 2 ;;
    --bin) bin=$2; shift 2 ;;
    --) shift; break ;;
    *) echo "spoken_voices.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
mkdir -p "$out"
sub="$out/corpus.tsv"
# Only authoring rows are kept: a held-out row is never said here.
awk -F'\t' -v every="$every" 'BEGIN{OFS="\t"} /^#/ || $1=="question" {print; next}
  $3=="author" {n++; if (n % every == 0) print}' "$corpus" > "$sub"
run() {  # NAME VOICES
  local t0=$SECONDS
  nice -n 10 "$bin" eval-dialogue --spoken --voices "$2" --corpus "$sub" --half author --without-own-examples \
    --quiet "${extra[@]}" > "$out/$1.txt" 2>&1 || { echo "$1 failed, see $out/$1.txt" >&2; return 1; }
  echo "$1: $((SECONDS - t0)) s" >> "$out/$1.txt"
}
extra=("$@")
pids=()
if [[ $group != measure ]]; then run tune "$TUNE" & pids+=($!); fi
if [[ $group != tune ]]; then run measure "$MEASURE" & pids+=($!); fi
for p in "${pids[@]}"; do wait "$p"; done
for f in tune measure; do
  [[ -f $out/$f.txt ]] || continue
  echo "== $f voices"; grep -E '^voice |^all voices|^author |: [0-9]+ s$' "$out/$f.txt" | grep -v '^miss'
done
