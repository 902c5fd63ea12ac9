#!/usr/bin/env bash
# Vendors uPlot (the plotting library of `biped view`'s page) into third_party/uplot/:
# fetches the pinned release from the npm registry with `npm pack` into a temporary
# folder, checks it against the registry's recorded sha512, and copies the minified
# browser build, its CSS and its licence. Run once when changing the version; the
# build and `biped view` never touch the network (the copied files are committed).
set -euo pipefail
VERSION=1.6.32
INTEGRITY='sha512-KIMVnG68zvu5XXUbC4LQEPnhwOxBuLyW1AHtpm6IKTXImkbLgkMy+jabjLgSLMasNuGGzQm/ep3tOkyTxpiQIw=='
root=$(cd "$(dirname "$0")/.." && pwd)
dest="$root/third_party/uplot"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
(cd "$tmp" && npm pack --silent "uplot@$VERSION" >/dev/null)
tarball="$tmp/uplot-$VERSION.tgz"
got="sha512-$(node -e 'const c=require("crypto"),f=require("fs");process.stdout.write(c.createHash("sha512").update(f.readFileSync(process.argv[1])).digest("base64"))' "$tarball")"
if [ "$got" != "$INTEGRITY" ]; then
  echo "vendor_uplot: uplot@$VERSION: integrity $got, expected $INTEGRITY" >&2
  exit 1
fi
tar -xzf "$tarball" -C "$tmp"
mkdir -p "$dest"
cp "$tmp/package/dist/uPlot.iife.min.js" "$tmp/package/dist/uPlot.min.css" "$tmp/package/LICENSE" "$dest/"
printf 'uplot %s\n%s\nfrom the npm registry by scripts/vendor_uplot.sh\n' "$VERSION" "$INTEGRITY" >"$dest/VERSION"
echo "vendor_uplot: uplot $VERSION -> ${dest#"$root"/}/"
