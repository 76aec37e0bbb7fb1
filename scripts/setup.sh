#!/usr/bin/env bash
# Set up strainwave on a fresh Debian machine: system packages (when run as root), a venv in
# .venv and the package with its extras.  Idempotent: re-running skips what is present.
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PYTHON:-python3}

need_apt=()
command -v chromium >/dev/null 2>&1 || need_apt+=(chromium)
command -v freecadcmd >/dev/null 2>&1 || need_apt+=(freecad)
[ -e /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf ] || need_apt+=(fonts-dejavu-core)
if [ ${#need_apt[@]} -gt 0 ]; then
  if [ "$(id -u)" = 0 ]; then
    export DEBIAN_FRONTEND=noninteractive
    echo "setup: apt-get install ${need_apt[*]}" >&2
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends "${need_apt[@]}" >/dev/null
  else
    echo "setup: not root, skipping system packages ${need_apt[*]} (browser / FreeCAD tests will skip)" >&2
  fi
fi

if [ ! -x .venv/bin/python ]; then
  "$PY" -m venv .venv
fi
.venv/bin/python -m pip install -q --upgrade pip
.venv/bin/python -m pip install -q -e ".[test,plot,cad,sweep,ui,load]"
echo "setup: done ($(.venv/bin/python -c 'import strainwave; print("strainwave", strainwave.__version__)'))" >&2
