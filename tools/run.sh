#!/usr/bin/env bash
# The README's first command: install what is missing, build, and run the main job.
# Until the live kiosk (`dubravka run`) exists, the main job replays the bundled recorded session
# through the bus on a virtual clock and writes its event log.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
cmake --preset default -DDUBRAVKA_BUILD_TESTS=OFF -DDUBRAVKA_BUILD_BENCH=OFF >/dev/null
cmake --build --preset default -j"$(nproc)" --target dubravka
session=${1:-tests/recorded_sessions/synthetic_two_visitors}
build/default/app/dubravka replay "$session" --log build/replay-events.jsonl "${@:2}"
