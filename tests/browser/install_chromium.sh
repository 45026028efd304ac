#!/usr/bin/env bash
# Install the Debian packages the tests drive for real when they are missing and we may: `chromium` for the
# browser tests (tests/browser) and `bubblewrap` for the grading sandbox (course/sandbox.py, tests/course).
#
# Idempotent and quiet: when every command is on PATH it returns at once. Otherwise it installs the missing
# packages with apt-get as root, or through sudo when sudo needs no password (the tested configuration includes
# apt's recommended packages, fonts among them). When it may not install, or apt-get fails, it says so on stderr
# and exits 0, so that `make test` still runs the other tests: those tests then skip with that reason on a
# developer's machine. In CI (CI=true) a package that cannot be installed is a failure: exit 1.
# Never `playwright install`: the tests drive the system Chromium through Playwright's executable_path.
set -euo pipefail

declare -A wanted=([chromium]=chromium [bwrap]=bubblewrap)
missing=()
for cmd in "${!wanted[@]}"; do
    command -v "$cmd" >/dev/null 2>&1 || missing+=("${wanted[$cmd]}")
done
[ ${#missing[@]} -eq 0 ] && exit 0

give_up() {
    echo "install_chromium.sh: ${missing[*]} not installed: $1" >&2
    case "${CI:-}" in
        true | 1 | yes) exit 1 ;;
        *) echo "install_chromium.sh: the tests that need them will skip" >&2; exit 0 ;;
    esac
}

if [ "$(id -u)" -eq 0 ]; then
    as_root=()
elif command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
    as_root=(sudo -n)
else
    give_up "this user may not install them (run: sudo apt-get install ${missing[*]})"
fi

if ! command -v apt-get >/dev/null 2>&1; then
    give_up "there is no apt-get here"
fi

log="$(mktemp)"
trap 'rm -f "$log"' EXIT
echo "install_chromium.sh: installing ${missing[*]} with apt-get (once)" >&2
if ! { "${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -qq &&
       "${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}"; } >"$log" 2>&1; then
    tail -n 20 "$log" >&2
    give_up "apt-get could not install them"
fi
for cmd in "${!wanted[@]}"; do
    command -v "$cmd" >/dev/null 2>&1 || give_up "apt-get ran but $cmd is not on PATH"
done
