# Sourced by ci/python.sh and ci/spark.sh: `pinned_venv VENV REQUIREMENTS` makes the virtual
# environment VENV with the pinned packages of REQUIREMENTS, or keeps it while that file is
# unchanged (its hash is kept in VENV/.requirements.sha256). Needs the caller's `fail`.
pinned_venv() {
    local venv=$1 req=$2 want py
    want=$(sha256sum "$req" | cut -d' ' -f1)
    if [ "$(cat "$venv/.requirements.sha256" 2>/dev/null)" = "$want" ] && "$venv/bin/python" -c 'import sys' 2>/dev/null; then
        return 0
    fi
    echo "creating $venv from ${req#"$ROOT"/}"
    rm -rf "$venv"
    py=$(command -v python3) || fail "no python3"
    if ! "$py" -m venv "$venv" 2>/dev/null; then
        # Debian's python3 needs its venv module as a package.
        apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq python3-venv >/dev/null \
            && "$py" -m venv "$venv" || fail "cannot create a virtual environment with $py"
    fi
    "$venv/bin/python" -m pip install -q --disable-pip-version-check -r "$req" || fail "pip install -r ${req#"$ROOT"/}"
    echo "$want" > "$venv/.requirements.sha256"
}
