#!/bin/sh
# build_slides: the Marp decks slides/NN_*.md to HTML in out/slides/ (what `./ris slides` calls).
#   tools/build_slides.sh [OUT_DIR]        default OUT_DIR: out/slides
# Installs @marp-team/marp-cli from slides/package-lock.json with `npm ci` when slides/node_modules
# is missing or older than the lock file. HTML needs no browser (Marp uses one only for PDF/PNG).
# The decks' figures are committed under slides/figures/ and copied beside the HTML, so the relative
# paths of the decks stay valid in out/slides/.
set -eu

ROOT=$(cd "$(dirname "$0")/.." && pwd)
SLIDES="$ROOT/slides"
OUT="${1:-$ROOT/out/slides}"

die() { printf 'build_slides: error: %s\n' "$*" >&2; exit 2; }

command -v npm >/dev/null 2>&1 || die "npm is missing (Debian: apt-get install nodejs npm)"
MARP="$SLIDES/node_modules/.bin/marp"
STAMP="$SLIDES/node_modules/.package-lock.json"
if [ ! -x "$MARP" ] || [ ! -f "$STAMP" ] || [ "$SLIDES/package-lock.json" -nt "$STAMP" ]; then
  printf 'build_slides: npm ci in %s\n' "$SLIDES" >&2
  (cd "$SLIDES" && npm ci --no-audit --no-fund >&2) || die "npm ci failed"
fi

mkdir -p "$OUT"
if [ -d "$SLIDES/figures" ]; then
  rm -rf "$OUT/figures"
  cp -R "$SLIDES/figures" "$OUT/figures"
fi
n=0
for deck in "$SLIDES"/[0-9]*.md; do
  [ -f "$deck" ] || continue
  name=$(basename "$deck" .md)
  "$MARP" --no-stdin --html=false "$deck" -o "$OUT/$name.html" >&2 || die "marp failed on $deck"
  n=$((n + 1))
done
[ "$n" -gt 0 ] || die "no decks in $SLIDES"
printf 'build_slides: %d decks in %s\n' "$n" "$OUT" >&2
