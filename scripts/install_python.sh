#!/usr/bin/env bash
# Installs `import multigrain` into a Python interpreter: the release build (scripts/build.sh,
# which installs what it needs), then pip installs the built package from build/python.
#   bash scripts/install_python.sh                  # the system's /usr/bin/python3 (--user if not root)
#   bash scripts/install_python.sh venv/bin/python  # a virtual environment's
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
python=${1:-/usr/bin/python3}
command -v "$python" > /dev/null || { echo "no Python interpreter '$python'" >&2; exit 1; }
bash "$here/scripts/build.sh"
user=()
if [ "$(id -u)" != 0 ] && [ -z "$("$python" -c 'import sys; print(sys.prefix != sys.base_prefix or "")')" ]; then
  user=(--user)
fi
# Debian's pip refuses the system interpreter without this flag (PEP 668); a venv ignores it.
"$python" -m pip install --no-build-isolation --no-deps --break-system-packages "${user[@]}" \
  "$here/build/python"
"$python" -c 'import multigrain; print("multigrain", multigrain.__file__)'
