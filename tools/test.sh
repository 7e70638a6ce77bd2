#!/usr/bin/env bash
# The README's second command (and what .ci/run calls): install what is missing, then build and run
# every test three ways: a normal build, AddressSanitizer + UBSan, and ThreadSanitizer on the
# concurrent core (bus, clock, reorderer).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/check-shared.sh
bash tools/install-deps.sh
jobs=$(nproc)
export CTEST_OUTPUT_ON_FAILURE=1

# Unity builds (CMake's UNITY_BUILD, batches of $unity_batch sources per target) for the two full builds:
# the heavy headers (nlohmann-json, OpenCV, CLI11, GoogleTest) are parsed once per batch instead of once
# per file. Measured in bench/README.md "CI time". Only here: the presets stay file by file, so that a
# developer's one-file change recompiles one file. DUBRAVKA_UNITY=OFF builds file by file here too.
unity=${DUBRAVKA_UNITY:-ON}
unity_batch=${DUBRAVKA_UNITY_BATCH:-16}
unity_flags=(-DCMAKE_UNITY_BUILD="$unity" -DCMAKE_UNITY_BUILD_BATCH_SIZE="$unity_batch")

# ctest starts the tests it knows to be long first (its cost data from earlier runs); a fresh clone has none,
# so it gets the costs of a measured run (tools/ctest-costs/), and the long tests no longer start last.
seed_costs() {
  local dir=build/$1/Testing/Temporary
  if [ ! -f "$dir/CTestCostData.txt" ] && [ -f "tools/ctest-costs/$1.txt" ]; then
    mkdir -p "$dir"
    cp "tools/ctest-costs/$1.txt" "$dir/CTestCostData.txt"
  fi
}

echo "== optimized build (Release: the same code as the default preset, without debug info)"
cmake --preset ci "${unity_flags[@]}" >/dev/null
cmake --build --preset ci -j"$jobs"
seed_costs ci
ctest --preset ci

# The sanitize test preset leaves out the five tests that run the whole perception pipeline over the long
# recorded clips (the bundled session replays, Pipeline.VisitorsWalkInTurnAwayAndLeave, ...RenderedVisitorsClip,
# ...BundledSyntheticSession): dlib's upsampled HOG detector under ASan takes 2-3 minutes per clip, which
# would push the run past CI's 45 minutes. They run in the optimized pass; the same code runs under the
# sanitizers in the perception, replay and kiosk tests on short inputs. Also left out there: the recorded
# sessions' full replays, the long-stand and two-replay video tests, the browser tests, and
# AsrPipeline.EachUtteranceInRealTime... (paced in real time: unoptimized ASan code with the
# open-vocabulary search cannot keep up, which says nothing about the code; it runs in the optimized pass),
# and RenderedPose.YawErrorAndAttention... (40 s under ASan; the product code it runs is run under the
# sanitizers by shorter tests: the visitor renderer by RenderVisitor.* and TwoCameras.*, the face analyzer by
# FaceDetection.* and HeadPose.*, the pose evaluation by GroundTruth.EvaluatesLabelledImages), and
# RobustMatching.ATourAnswerNearADeclineAsksAgain (two leave-one-out corpus runs: 8 s optimized, over 120 s
# under ASan; the decline margin it checks runs there in RobustMatching.OutOfScopeQuestionsSharing... and
# TheTourAnswersTheCorpusSubset, on the same script), and TheTourAnswersTheCorpusSubset itself (34 s under ASan;
# retrieval and the classifier run there in OutOfScopeQuestionsSharing... and YesWithAWish.*). The
# split-process tests (MqttSplit, MqttRender) are not run there, so their programs are not built there.
echo "== AddressSanitizer + UndefinedBehaviorSanitizer"
cmake --preset sanitize "${unity_flags[@]}" >/dev/null
cmake --build --preset sanitize -j"$jobs"
seed_costs sanitize
ctest --preset sanitize

echo "== ThreadSanitizer (bus, clock, reorderer, the MQTT bus against a real broker)"
cmake --preset tsan >/dev/null
cmake --build --preset tsan -j"$jobs" --target core_concurrency_tests mqtt_concurrency_tests
ctest --preset tsan
