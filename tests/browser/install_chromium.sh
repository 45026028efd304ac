#!/usr/bin/env bash
# Install Debian's `chromium` for the browser tests (tests/browser) when it is missing and we may.
#
# Idempotent and quiet: when `chromium` is on PATH it returns at once. Otherwise it installs the package with
# apt-get as root, or through sudo when sudo needs no password (the tested configuration includes apt's
# recommended packages, fonts among them). When it may not install, or apt-get fails, it says so on stderr and
# exits 0, so that `make test` still runs the other tests: the browser tests then skip with that reason on a
# developer's machine. In CI (CI=true) a browser that cannot be installed is a failure: exit 1.
# Never `playwright install`: the tests drive the system Chromium through Playwright's executable_path.
set -euo pipefail

if command -v chromium >/dev/null 2>&1; then
    exit 0
fi

give_up() {
    echo "install_chromium.sh: chromium is not installed: $1" >&2
    case "${CI:-}" in
        true | 1 | yes) exit 1 ;;
        *) echo "install_chromium.sh: the browser tests will skip" >&2; exit 0 ;;
    esac
}

if [ "$(id -u)" -eq 0 ]; then
    as_root=()
elif command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
    as_root=(sudo -n)
else
    give_up "this user may not install it (run: sudo apt-get install chromium)"
fi

if ! command -v apt-get >/dev/null 2>&1; then
    give_up "there is no apt-get here; put a chromium binary on PATH"
fi

log="$(mktemp)"
trap 'rm -f "$log"' EXIT
echo "install_chromium.sh: installing chromium with apt-get (once)" >&2
if ! { "${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -qq &&
       "${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium; } >"$log" 2>&1; then
    tail -n 20 "$log" >&2
    give_up "apt-get could not install it"
fi
command -v chromium >/dev/null 2>&1 || give_up "apt-get installed the package but chromium is not on PATH"
