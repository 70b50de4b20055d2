#!/usr/bin/env bash
# One idempotent setup path for the whole workspace:
#   1. Debian packages listed in tools/apt-packages.txt (only the missing ones),
#   2. a virtualenv .venv made from /usr/bin/python3 --system-site-packages,
#   3. the pinned Python requirements (re-installed only when requirements.txt changes),
#   4. catkin_make with the virtualenv's interpreter.
# Safe to re-run; when nothing changed it takes a few seconds.
set -eo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
log() { printf '[setup] %s\n' "$*"; }
# One setup at a time per checkout: parallel catkin_make runs would corrupt build/.
mkdir -p "$ROOT/.stamps"
exec 9>"$ROOT/.stamps/setup.lock"
flock 9

# --- 1. Debian packages -------------------------------------------------------------------
missing=()
while read -r pkg; do
  [[ -z "$pkg" || "$pkg" == \#* ]] && continue
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$pkg")
  fi
done < tools/apt-packages.txt
if ((${#missing[@]})); then
  log "installing Debian packages: ${missing[*]}"
  SUDO=""
  [[ $(id -u) -ne 0 ]] && SUDO="sudo"
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# --- 2. virtualenv ----------------------------------------------------------------------------
VENV="$ROOT/.venv"
if [[ ! -x "$VENV/bin/python3" ]]; then
  log "creating virtualenv $VENV"
  /usr/bin/python3 -m venv --system-site-packages "$VENV"
fi

# --- 3. Python requirements -----------------------------------------------------------------
mkdir -p "$ROOT/.stamps"
req_sum=$(sha256sum requirements.txt | cut -d' ' -f1)
if [[ "$(cat .stamps/requirements.sha256 2>/dev/null)" != "$req_sum" ]]; then
  log "installing Python requirements"
  "$VENV/bin/python3" -m pip install -q --disable-pip-version-check -r requirements.txt
  echo "$req_sum" > .stamps/requirements.sha256
fi

# --- 4. catkin workspace --------------------------------------------------------------------
# The interpreter choice sticks in the CMake cache; rebuild from scratch if it differs.
if [[ -f build/CMakeCache.txt ]] && ! grep -q "PYTHON_EXECUTABLE:FILEPATH=$VENV/bin/python3\$" build/CMakeCache.txt; then
  log "build/ was configured with another Python: rebuilding"
  rm -rf build devel
fi
log "catkin_make"
if ! catkin_make -DPYTHON_EXECUTABLE="$VENV/bin/python3" -DCATKIN_ENABLE_TESTING=ON > .stamps/catkin_make.log 2>&1; then
  tail -n 60 .stamps/catkin_make.log
  log "catkin_make failed (full log: .stamps/catkin_make.log)"
  exit 1
fi
log "ready"
