#!/usr/bin/env bash
# Install the Khronos glTF-Validator (a Node library, no CLI) that the tests run on msp's .glb
# and .gltf output, pinned to one version, outside the source tree (idempotent).
# Usage: scripts/install-gltf-validator.sh
#   Installs into ${MSP_NODE_DIR:-$HOME/.cache/msp-node}/node_modules/gltf-validator.
#   npm's output goes to stderr; stdout is exactly one line: the install directory, which
#   scripts/test.sh passes to CMake as MSP_GLTF_VALIDATOR_DIR.
set -euo pipefail

version="2.0.0-dev.3.10"
dir="${MSP_NODE_DIR:-$HOME/.cache/msp-node}"
package_json="$dir/node_modules/gltf-validator/package.json"

for tool in node npm; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "install-gltf-validator: '$tool' not found; install Node.js (Debian: apt-get install nodejs npm)" >&2
    exit 1
  fi
done

installed_version() {
  [ -f "$package_json" ] || return 0
  node -e 'process.stdout.write(String(require(process.argv[1]).version))' "$package_json" 2>/dev/null || true
}

if [ "$(installed_version)" = "$version" ]; then
  echo "install-gltf-validator: gltf-validator $version already in $dir" >&2
else
  echo "install-gltf-validator: installing gltf-validator $version into $dir" >&2
  mkdir -p "$dir"
  npm install --prefix "$dir" --no-audit --no-fund --no-save --no-package-lock \
    "gltf-validator@$version" >&2
  if [ "$(installed_version)" != "$version" ]; then
    echo "install-gltf-validator: npm finished but $package_json is missing or not version $version" >&2
    exit 1
  fi
fi
echo "$dir"
