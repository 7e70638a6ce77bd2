#!/usr/bin/env bash
# The README's first command: install what is missing, build, and run the main job.
# The main job is the kiosk, `dubravka run`: live when a camera is present, otherwise it replays the
# bundled recorded session in real time through the whole pipeline (perception, ASR, dialogue,
# realizer with espeak-ng speech), prints what the agent says, checks the session's expectations,
# and writes the bus traffic and the agent's voice under build/. Dubravka is drawn in a window when
# there is a display, else into build/kiosk.mp4 with her voice: its last line names that file.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/check-shared.sh
bash tools/install-deps.sh
cmake --preset default -DDUBRAVKA_BUILD_TESTS=OFF -DDUBRAVKA_BUILD_BENCH=OFF >/dev/null
cmake --build --preset default -j"$(nproc)" --target dubravka
build/default/app/dubravka run --log build/kiosk-events.jsonl --audio-out build/kiosk-voice.wav "$@"
