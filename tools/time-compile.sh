#!/usr/bin/env bash
# Compiler (and linker) launcher that logs what each step costs: CPU seconds (user + system), wall
# seconds, peak memory and the file it made. For finding where a cold build's time goes:
#   cmake --preset ci -B build/timed -DCMAKE_CXX_COMPILER_LAUNCHER=$PWD/tools/time-compile.sh \
#         -DCMAKE_CXX_LINKER_LAUNCHER=$PWD/tools/time-compile.sh
#   DUBRAVKA_COMPILE_LOG=/tmp/compile.tsv cmake --build build/timed -j2
#   bash tools/compile-report.sh /tmp/compile.tsv
# Log lines (tab-separated): kind (compile|link), cpu_s, wall_s, max_rss_kb, output file.
set -uo pipefail
log=${DUBRAVKA_COMPILE_LOG:-/tmp/dubravka-compile.tsv}
out="?"
kind=link
prev=""
for a in "$@"; do
  [[ $prev == "-o" ]] && out=$a
  [[ $a == "-c" ]] && kind=compile
  prev=$a
done
stats=$(mktemp)
/usr/bin/time -f '%U %S %e %M' -o "$stats" "$@"
rc=$?
read -r user sys wall rss < <(tail -n 1 "$stats")
rm -f "$stats"
cpu=$(awk -v u="$user" -v s="$sys" 'BEGIN { printf "%.2f", u + s }')
# One short line per step: concurrent appends of a line this size are atomic.
printf '%s\t%s\t%s\t%s\t%s\n' "$kind" "$cpu" "$wall" "$rss" "$out" >>"$log"
exit $rc
