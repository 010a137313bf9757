#!/usr/bin/env bash
# The real public data of omnilrf's real-data experiments and tests (data/README.md names each
# file's origin, citation and licence; data/real-data.tsv its SHA-256 and download address).
#
#   scripts/fetch-data.sh DIR           download every file that has a public address into DIR
#                                       (skipping files already there and intact), then verify
#   scripts/fetch-data.sh --verify DIR  check the SHA-256 of every listed file present in DIR;
#                                       fails on a file that differs; lists the missing ones
#   scripts/fetch-data.sh --list        the listed files: path, origin, address
#
# Files without a public address (the text conversions of the bags, the CARMEN logs and
# relations as re-distributed) are reported with where to get them; `--verify` fails only on a
# changed file, or on a missing one with --strict. Point omnilrf at DIR with OMNILRF_DATA=DIR
# (or --data-dir DIR); data/real under the project is found without either.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
manifest=$here/data/real-data.tsv

usage() { sed -n '2,14p' "$0" | sed 's/^# \{0,1\}//'; exit 2; }

mode=fetch strict=0
while [ $# -gt 0 ]; do
  case $1 in
    --verify) mode=verify ;;
    --list) mode=list ;;
    --strict) strict=1 ;;
    -h|--help) usage ;;
    -*) echo "fetch-data: error: unknown option $1" >&2; exit 2 ;;
    *) break ;;
  esac
  shift
done

entries() { grep -v '^#' "$manifest"; }

if [ "$mode" = list ]; then
  entries | awk -F'\t' '{ printf "%s\t%s\t%s\n", $2, $3, $4 }'
  exit 0
fi
[ $# -eq 1 ] || usage
dir=$1

sha() { sha256sum "$1" | cut -d' ' -f1; }

download() {  # URL PATH-IN-DIR
  local url=$1 target=$dir/$2 tmp
  tmp=$(mktemp)
  if ! curl -fsSL --retry 2 -o "$tmp" "$url"; then
    rm -f "$tmp"; echo "fetch-data: could not download $url" >&2; return 1
  fi
  mkdir -p "$(dirname "$target")"
  case $url in
    *.zip) python3 -c 'import sys, zipfile; z = zipfile.ZipFile(sys.argv[1]); open(sys.argv[2] + ".part", "wb").write(z.read(sys.argv[3]))' \
             "$tmp" "$target" "$(basename "$target")" && mv "$target.part" "$target" ;;
    *) mv "$tmp" "$target" ;;
  esac
  rm -f "$tmp"
}

if [ "$mode" = fetch ]; then
  command -v curl >/dev/null || { echo "fetch-data: error: needs curl" >&2; exit 2; }
  mkdir -p "$dir"
  failed=0
  while IFS=$'\t' read -r sum path origin url; do
    if [ -f "$dir/$path" ] && [ "$(sha "$dir/$path")" = "$sum" ]; then continue; fi
    if [ "$url" = - ]; then continue; fi
    echo "fetch-data: $path <- $url"
    download "$url" "$path" || failed=1
  done < <(entries)
  [ $failed -eq 0 ] || echo "fetch-data: some downloads failed (no network?)" >&2
fi

# Verify.
[ -d "$dir" ] || { echo "fetch-data: error: $dir: no such folder" >&2; exit 2; }
ok=0 bad=0 missing=0
while IFS=$'\t' read -r sum path origin url; do
  if [ ! -f "$dir/$path" ]; then
    missing=$((missing + 1))
    if [ "$url" = - ]; then
      echo "missing: $path (no public download; origin '$origin' in data/README.md)"
    else
      echo "missing: $path (scripts/fetch-data.sh $dir downloads it)"
    fi
  elif [ "$(sha "$dir/$path")" = "$sum" ]; then
    ok=$((ok + 1))
  else
    bad=$((bad + 1))
    echo "CHANGED: $path: SHA-256 differs from data/real-data.tsv"
  fi
done < <(entries)
echo "fetch-data: $dir: $ok files verified, $bad changed, $missing missing"
[ $bad -eq 0 ] || exit 1
[ $strict -eq 0 ] || [ $missing -eq 0 ] || exit 1
