# Shared helpers for scripts/*.sh (sourced, not run).
step() { printf '\n==> %s\n' "$*"; }

# Creates .venv and installs tests/python/requirements.txt into it, once per change of
# that file (a stamp records what was installed).
ensure_venv() {
  local req=tests/python/requirements.txt stamp=.venv/.requirements
  if [ ! -x .venv/bin/python ]; then
    python3 -m venv .venv
  fi
  if ! cmp -s "$req" "$stamp" 2>/dev/null; then
    .venv/bin/python -m pip install --disable-pip-version-check -q -r "$req"
    cp "$req" "$stamp"
  fi
}
