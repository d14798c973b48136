#!/usr/bin/env bash
# Installs Debian's chromium (headless, WebGL 2 on SwiftShader) for the browser tests, unless a
# chromium is already on the PATH. Prints the browser's path on stdout; logs go to stderr.
set -euo pipefail
for c in chromium chromium-browser google-chrome; do
    if command -v "$c" >/dev/null 2>&1 && "$c" --version >/dev/null 2>&1; then
        command -v "$c"
        exit 0
    fi
done
sudo=""
if [ "$(id -u)" != 0 ]; then
    command -v sudo >/dev/null || { echo "install-chromium: not root and no sudo" >&2; exit 1; }
    sudo="sudo"
fi
echo "install-chromium: apt-get install chromium" >&2
$sudo env DEBIAN_FRONTEND=noninteractive apt-get update -q >&2
$sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -q chromium >&2
command -v chromium
