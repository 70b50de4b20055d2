#!/usr/bin/env bash
# One idempotent setup path for the whole workspace, in two profiles.
#
# PC / simulator profile (the default; `make setup`):
#   1. Debian packages listed in tools/apt-packages.txt (only the missing ones),
#   2. a virtualenv .venv made from /usr/bin/python3 --system-site-packages,
#   3. the pinned Python requirements (re-installed only when requirements.txt changes),
#   4. catkin_make with the virtualenv's interpreter into build/ and devel/.
#
# Robot profile (`tools/setup.sh --robot`, `make setup PROFILE=robot`): only what a robot needs.
#   1. tools/apt-packages.txt minus tools/apt-packages-pc-only.txt, plus
#      tools/apt-packages-robot.txt (Debian's OpenCV with GStreamer, numpy, serial, smbus, ...),
#   2. a virtualenv .venv-robot (same recipe), 3. requirements-robot.txt (onnxruntime, paho-mqtt),
#   4. catkin_make into build-robot/ and devel-robot/, so the PC build is left alone.
#   --with-tests also installs what the robot profile's tests need (tools/apt-packages-robot-tests.txt).
# Safe to re-run; when nothing changed it takes a few seconds.
set -eo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
log() { printf '[setup] %s\n' "$*"; }

PROFILE=pc
WITH_TESTS=0
for arg in "$@"; do
  case "$arg" in
    --robot) PROFILE=robot ;;
    --pc) PROFILE=pc ;;
    --with-tests) WITH_TESTS=1 ;;
    -h|--help) sed -n '2,17p' "${BASH_SOURCE[0]}"; exit 0 ;;
    *) log "unknown option $arg (use --robot, --with-tests)"; exit 2 ;;
  esac
done
if [[ "$PROFILE" == robot ]]; then
  VENV="$ROOT/.venv-robot"; REQUIREMENTS=requirements-robot.txt
  BUILD_DIR=build-robot; DEVEL_DIR=devel-robot; STAMP=robot-
else
  VENV="$ROOT/.venv"; REQUIREMENTS=requirements.txt
  BUILD_DIR=build; DEVEL_DIR=devel; STAMP=""
fi

# The robot profile installs Debian 12's own ROS packages: say what to do elsewhere.
OS_RELEASE=${MORBOT_OS_RELEASE:-/etc/os-release}   # another file: for the tests of this check
if [[ "$PROFILE" == robot && -r "$OS_RELEASE" ]]; then
  # shellcheck disable=SC1090
  os_id=$(. "$OS_RELEASE"; echo "${ID:-}"); os_version=$(. "$OS_RELEASE"; echo "${VERSION_ID:-}")
  if [[ "$os_id" == ubuntu && "$os_version" == 18.04 ]]; then
    log "Ubuntu 18.04 (JetPack 4): ROS Noetic does not install here; run the workspace in the"
    log "Debian 12 container instead: tools/jetson/run_container.sh (docs/install_jetbot.md, section 2)"
    exit 2
  fi
  if [[ "$os_id" == ubuntu && "$os_version" == 20.04 ]] || [[ -d /opt/ros/noetic ]]; then
    log "Ubuntu 20.04 / ROS Noetic: this script would install Debian 12's ROS packages, which"
    log "conflict with Noetic's. Use rosdep and requirements-noetic-py38.txt instead"
    log "(docs/install_jetbot.md, section 3). Nothing was changed."
    exit 2
  fi
  if [[ "$os_id" != debian && "$os_id" != raspbian ]] || [[ "${os_version%%.*}" != 12 ]]; then
    log "warning: the robot profile is made for Debian 12 / Raspberry Pi OS bookworm, this is $os_id $os_version"
  fi
fi

# The Debian packages of a profile, one per line.
apt_packages() {
  if [[ "$PROFILE" == robot ]]; then
    grep -vxF -f <(grep -v '^#' tools/apt-packages-pc-only.txt) tools/apt-packages.txt || true
    cat tools/apt-packages-robot.txt
    ((WITH_TESTS)) && cat tools/apt-packages-robot-tests.txt
  else
    cat tools/apt-packages.txt
  fi
  return 0
}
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
done < <(apt_packages)
if ((${#missing[@]})); then
  log "installing Debian packages: ${missing[*]}"
  SUDO=""
  [[ $(id -u) -ne 0 ]] && SUDO="sudo"
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# --- 2. virtualenv ----------------------------------------------------------------------------
if [[ ! -x "$VENV/bin/python3" ]]; then
  log "creating virtualenv $VENV"
  /usr/bin/python3 -m venv --system-site-packages "$VENV"
fi

# --- 3. Python requirements -----------------------------------------------------------------
mkdir -p "$ROOT/.stamps"
req_sum=$(sha256sum "$REQUIREMENTS" | cut -d' ' -f1)
if [[ "$(cat ".stamps/${STAMP}requirements.sha256" 2>/dev/null)" != "$req_sum" ]]; then
  log "installing Python requirements ($REQUIREMENTS)"
  "$VENV/bin/python3" -m pip install -q --disable-pip-version-check -r "$REQUIREMENTS"
  echo "$req_sum" > ".stamps/${STAMP}requirements.sha256"
fi
if [[ "$PROFILE" == robot ]]; then
  # Debian's OpenCV (with GStreamer) must be the one imported: refuse a pip OpenCV in the venv.
  if "$VENV/bin/python3" -m pip list --disable-pip-version-check 2>/dev/null | grep -iE '^opencv(-contrib)?-python'; then
    log "a pip OpenCV is installed in $VENV and would shadow Debian's python3-opencv: remove $VENV and re-run"
    exit 1
  fi
fi

# --- 4. catkin workspace --------------------------------------------------------------------
# The interpreter choice sticks in the CMake cache; rebuild from scratch if it differs.
if [[ -f "$BUILD_DIR/CMakeCache.txt" ]] && ! grep -q "PYTHON_EXECUTABLE:FILEPATH=$VENV/bin/python3\$" "$BUILD_DIR/CMakeCache.txt"; then
  log "$BUILD_DIR/ was configured with another Python: rebuilding"
  rm -rf "$BUILD_DIR" "$DEVEL_DIR"
fi
log "catkin_make ($BUILD_DIR/, $DEVEL_DIR/)"
build_args=()
[[ "$PROFILE" == robot ]] && build_args=(--build "$BUILD_DIR" -DCATKIN_DEVEL_PREFIX="$ROOT/$DEVEL_DIR")
if ! catkin_make "${build_args[@]}" -DPYTHON_EXECUTABLE="$VENV/bin/python3" -DCATKIN_ENABLE_TESTING=ON > ".stamps/${STAMP}catkin_make.log" 2>&1; then
  tail -n 60 ".stamps/${STAMP}catkin_make.log"
  log "catkin_make failed (full log: .stamps/${STAMP}catkin_make.log)"
  exit 1
fi
log "ready ($PROFILE profile: source tools/env.sh${STAMP:+ robot})"
