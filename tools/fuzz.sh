#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan+UBSan) and runs each for SECONDS (default 600).
#   tools/fuzz.sh [SECONDS] [TARGET...]
# Seeds come from tests/fuzz/corpus/<name>/; the growing corpus and any crash files land in
# build/fuzz-corpus/<name>/. A crash stops that target and makes the script exit non-zero.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-600}
shift || true
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j"$(nproc)"
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  mapfile -t targets < <(find build/fuzz -maxdepth 4 -type f -executable -name 'fuzz_*' -printf '%f\n' | sort)
fi
status=0
for t in "${targets[@]}"; do
  exe=$(find build/fuzz -type f -executable -name "$t" | head -n1)
  name=${t#fuzz_}
  work="build/fuzz-corpus/$name"
  mkdir -p "$work"
  seeds=()
  extra=()
  [ -d "tests/fuzz/corpus/$name" ] && seeds=("tests/fuzz/corpus/$name")
  # Real inputs make better seeds than random bytes: the shared BML scripts, the project's AIML.
  case "$name" in
    realizer_bml) seeds+=("${DUBRAVKA_SHARED:-../shared}/bml") ;;
    script_parser) seeds+=(scripts tests/dialogue/data/bad); extra=(-dict=tests/fuzz/dialogue/aiml.dict) ;;
    jsgf) seeds+=(tests/asr/data); extra=(-dict=tests/fuzz/asr/jsgf.dict) ;;
    motion_data) seeds+=(assets/rigs assets/gestures) ;;
    render_glb) seeds+=("${DUBRAVKA_SHARED:-../shared}/assets/characters/robot_expressive"); extra=(-max_len=600000) ;;
  esac
  echo "== $t for ${seconds}s"
  if ! "$exe" -max_total_time="$seconds" -artifact_prefix="$work/" -print_final_stats=1 "${extra[@]}" "$work" "${seeds[@]}" \
       >"$work.log" 2>&1; then
    echo "!! $t found a problem: see $work.log and $work/crash-*"
    status=1
  fi
  grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb|^#[0-9]+.*DONE" "$work.log" || tail -n 3 "$work.log"
done
exit $status
