#!/usr/bin/env bash
# The shared folder (characters, speech clips, the thesis) is read in place, never copied here: it must
# sit beside the clone as ../shared, or be named by DUBRAVKA_SHARED. Said once, up front, instead of as
# a hundred failing tests that each cannot read a file under it.
set -euo pipefail
cd "$(dirname "$0")/.."
shared=${DUBRAVKA_SHARED:-$(cd .. && pwd)/shared}
if [ ! -d "$shared/assets/characters" ] || [ ! -d "$shared/assets/speech" ]; then
  echo "dubravka: the shared folder is missing: expected $shared/assets/characters and $shared/assets/speech." >&2
  echo "  Clone this repository beside the shared folder (as ../shared), or set DUBRAVKA_SHARED=/path/to/shared." >&2
  exit 1
fi
