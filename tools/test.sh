#!/usr/bin/env bash
# The README's second command (and what .ci/run calls): install what is missing, then build and run
# every test three ways: a normal build, AddressSanitizer + UBSan, and ThreadSanitizer on the
# concurrent core (bus, clock, reorderer).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
jobs=$(nproc)
export CTEST_OUTPUT_ON_FAILURE=1

echo "== optimized build (Release: the same code as the default preset, without debug info)"
cmake --preset ci >/dev/null
cmake --build --preset ci -j"$jobs"
ctest --preset ci

# The sanitize test preset leaves out the five tests that run the whole perception pipeline over the long
# recorded clips (the bundled session replays, Pipeline.VisitorsWalkInTurnAwayAndLeave, ...RenderedVisitorsClip,
# ...BundledSyntheticSession): dlib's upsampled HOG detector under ASan takes 2-3 minutes per clip, which
# would push the run past CI's 45 minutes. They run in the optimized pass; the same code runs under the
# sanitizers in the perception, replay and kiosk tests on short inputs. Also left out there: the recorded
# sessions' full replays, the long-stand and two-replay video tests, the browser tests, and
# AsrPipeline.EachUtteranceInRealTime... (paced in real time: unoptimized ASan code with the
# open-vocabulary search cannot keep up, which says nothing about the code; it runs in the optimized pass).
echo "== AddressSanitizer + UndefinedBehaviorSanitizer"
cmake --preset sanitize >/dev/null
cmake --build --preset sanitize -j"$jobs"
ctest --preset sanitize

echo "== ThreadSanitizer (bus, clock, reorderer)"
cmake --preset tsan >/dev/null
cmake --build --preset tsan -j"$jobs" --target core_concurrency_tests
ctest --preset tsan
