#!/usr/bin/env bash
# Front-end check of a unity build's batches (CMake's Unity/unity_*.cxx), without building: each batch
# through the compiler with -fsyntax-only, in parallel and in no target order, so one run names every
# collision (a name defined in two files of one batch) at once. Optimizer warnings (-Warray-bounds ...)
# need the real build. Usage: bash tools/unity-check.sh BUILD_DIR [JOBS [REGEX]]   (BUILD_DIR configured with
# -DCMAKE_UNITY_BUILD=ON; its compile_commands.json is read). Prints the failing batches' errors.
set -euo pipefail
build=${1:?usage: unity-check.sh BUILD_DIR [JOBS]}
jobs=${2:-$(nproc)}
only=${3:-}  # optional: only the batches whose path matches this regular expression
[ -f "$build/compile_commands.json" ] || { echo "unity-check: $build/compile_commands.json: not found (configure first)" >&2; exit 2; }
python3 - "$build/compile_commands.json" "$only" <<'PY' | xargs -0 -P "$jobs" -I{} bash -c '{}'
import json, re, shlex, sys
for c in json.load(open(sys.argv[1])):
    if "/Unity/" not in c["file"] or (sys.argv[2] and not re.search(sys.argv[2], c["file"])):
        continue
    args = shlex.split(c["command"])
    while args and not args[0].split("/")[-1].startswith(("g++", "c++", "clang++")):
        args.pop(0)  # a launcher (ccache, tools/time-compile.sh)
    out = []
    skip = False
    for a in args:
        if skip:
            skip = False
            continue
        if a == "-o":
            skip = True
            continue
        if a == "-c":
            continue
        out.append(a)
    cmd = "cd %s && %s -fsyntax-only > /tmp/unity-check.$$.log 2>&1 || { echo '== %s'; grep -E 'error' /tmp/unity-check.$$.log | head -20; }; rm -f /tmp/unity-check.$$.log" % (
        shlex.quote(c["directory"]), " ".join(shlex.quote(a) for a in out), c["file"])
    sys.stdout.write(cmd + "\0")
PY
