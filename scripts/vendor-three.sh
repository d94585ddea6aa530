#!/usr/bin/env bash
# Regenerates server/web/vendor/ from the npm package three@VERSION: the single module build
# (build/three.module.min.js), OrbitControls (its `from 'three'` rewritten to the file next to it,
# so the page needs no import map), the licence, and VERSION.txt with the sha256 of each file.
# Run by a person when upgrading three.js; needs npm and network access. Nothing in the build,
# the tests or bassod runs node: the vendored files are committed and embedded into bassod.
# usage: scripts/vendor-three.sh [VERSION]     (default: the pinned version below)
set -euo pipefail
cd "$(dirname "$0")/.."
version=${1:-0.170.0}
out=server/web/vendor
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

(cd "$work" && npm pack --silent "three@$version" >/dev/null)
tar xzf "$work/three-$version.tgz" -C "$work"
pkg=$work/package

mkdir -p "$out"
cp "$pkg/build/three.module.min.js" "$out/three.module.min.js"
sed "s#from 'three'#from './three.module.min.js'#" "$pkg/examples/jsm/controls/OrbitControls.js" \
  > "$out/OrbitControls.js"
if grep -q "from 'three'" "$out/OrbitControls.js"; then
  echo "vendor-three: OrbitControls still imports 'three'" >&2
  exit 1
fi
cp "$pkg/LICENSE" "$out/three-LICENSE.txt"
tarball_sha=$(sha256sum "$work/three-$version.tgz" | cut -d' ' -f1)
{
  echo "three.js $version from the npm registry (https://registry.npmjs.org/three/-/three-$version.tgz)"
  echo "tarball sha256 $tarball_sha"
  echo "regenerate: scripts/vendor-three.sh $version"
  (cd "$out" && sha256sum three.module.min.js OrbitControls.js three-LICENSE.txt)
} > "$out/VERSION.txt"
cat "$out/VERSION.txt"
