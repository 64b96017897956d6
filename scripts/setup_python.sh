#!/usr/bin/env bash
# Installs what `pip install .` and the Python tests need into python3 (called by scripts/setup.sh):
# the build requirements (so scripts/test_python.sh can build without pip's isolated environment, which
# would download them again), numpy, and pytest + Dask distributed for the tests. Pinned for reproducible
# runs; skip with LMHLS_WITH_PYTHON=0. Idempotent: pip skips what is already installed.
set -euo pipefail
[ "${LMHLS_WITH_PYTHON:-1}" = "1" ] || exit 0

packages=(
  nanobind==3.1.0
  scikit-build-core==1.2.0
  numpy==2.4.6
  pytest==9.2.0
  dask==2026.11.0
  distributed==2026.11.0
)
flags=(-q --disable-pip-version-check --root-user-action=ignore)
# Debian's own python3 refuses pip installs (PEP 668) unless told; a pyenv or venv python does not.
if python3 -c 'import os, sys, sysconfig; sys.exit(not os.path.exists(os.path.join(sysconfig.get_path("stdlib"), "EXTERNALLY-MANAGED")))'; then
  flags+=(--break-system-packages)
fi
if ! python3 -c 'import sys; sys.exit(sys.version_info < (3, 9))'; then
  echo "setup: python3 is older than 3.9; the Python module needs 3.9 or later" >&2
  exit 1
fi
missing=$(python3 - "${packages[@]}" <<'PY'
import sys
from importlib import metadata
for spec in sys.argv[1:]:
    name, version = spec.split("==")
    try:
        if metadata.version(name) == version:
            continue
    except metadata.PackageNotFoundError:
        pass
    print(spec)
PY
)
if [ -n "$missing" ]; then
  echo "setup: pip installing $(echo $missing)" >&2
  # shellcheck disable=SC2086
  python3 -m pip install "${flags[@]}" $missing
else
  echo "setup: Python packages present" >&2
fi
