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

# Installs the Debian packages providing the given commands (command:package pairs) when a
# command is missing: apt-get update only if the first install attempt fails. Needs root;
# otherwise says what is missing (the tests needing it skip with a message).
ensure_commands() {
  local missing=() pair
  for pair in "$@"; do
    command -v "${pair%%:*}" >/dev/null 2>&1 || missing+=("${pair#*:}")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  if [ "$(id -u)" -ne 0 ] || ! command -v apt-get >/dev/null 2>&1; then
    echo "note: ${missing[*]} not installed and cannot be installed here (not root or no apt-get)"
    return 0
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get install -y -q "${missing[@]}" >/dev/null 2>&1 ||
    { apt-get update -q >/dev/null && apt-get install -y -q "${missing[@]}" >/dev/null; }
}
