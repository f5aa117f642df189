#!/usr/bin/env bash
# Puts the Chinese dragon mesh at assets/dragon/ChineseDragon-10kv.off (used by
# scenes/dragon.json and scenes/tests/dragon_tiny.json). The mesh ships in CGAL's
# demo data, Debian package libcgal-demo (archive
# /usr/share/doc/libcgal-dev/data.tar.gz, member data/meshes/ChineseDragon-10kv.off).
# The package pulls in Qt and 24 MB of demos, so it is not installed: if the
# archive is absent, the .deb is only downloaded (apt-get download) into a
# temporary folder and the one file is extracted. Idempotent; verifies SHA-256.
# Exit 0 even if the download is impossible (the dragon scenes and test then
# report the missing file); exit 1 on a checksum mismatch.
set -euo pipefail
cd "$(dirname "$0")"
OUT=ChineseDragon-10kv.off
SHA256=f633bdfaac7a0f99e0fab668c34862f0c26f341cfdb4665bab282d79b788db02
MEMBER=data/meshes/ChineseDragon-10kv.off
if [ -s "$OUT" ] && echo "$SHA256  $OUT" | sha256sum -c --status; then exit 0; fi

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
ARCHIVE=/usr/share/doc/libcgal-dev/data.tar.gz
if [ ! -f "$ARCHIVE" ]; then
  fetch() { (cd "$tmp" && apt-get download -q libcgal-demo >/dev/null 2>&1); }
  if ! fetch; then
    SUDO=""
    [ "$(id -u)" -ne 0 ] && SUDO="sudo"
    $SUDO apt-get update -q >/dev/null 2>&1 || true
    if ! fetch; then
      echo "fetch_dragon: cannot download Debian's libcgal-demo; $OUT is missing (dragon scenes unavailable)" >&2
      exit 0
    fi
  fi
  dpkg-deb --fsys-tarfile "$tmp"/libcgal-demo_*.deb | tar -x -C "$tmp" ./usr/share/doc/libcgal-dev/data.tar.gz
  ARCHIVE="$tmp/usr/share/doc/libcgal-dev/data.tar.gz"
fi
tar -xzf "$ARCHIVE" -C "$tmp" "$MEMBER"
if ! echo "$SHA256  $tmp/$MEMBER" | sha256sum -c --status; then
  echo "fetch_dragon: $MEMBER from $ARCHIVE has an unexpected SHA-256" >&2
  exit 1
fi
mv "$tmp/$MEMBER" "$OUT.tmp.$$"
mv "$OUT.tmp.$$" "$OUT"
echo "fetch_dragon: wrote assets/dragon/$OUT"
