#!/usr/bin/env bash
# Hash every file `neusoga` writes for the shared data (ModelNet40 clouds and meshes in every
# view, COCO-MINI images with the identity and the parts segmenter, the built-in demos), with
# the timings taken out of the JSON reports, so that a refactoring can show that it changes no
# output:
#
#   bash scripts/hash-outputs.sh target/release/neusoga ../shared/data > before.txt
#   ... change ...
#   bash scripts/hash-outputs.sh target/release/neusoga ../shared/data > after.txt
#   diff before.txt after.txt
#
# Needs jq. Prints `sha256  relative/path` lines, sorted.
set -euo pipefail
bin=${1:?usage: hash-outputs.sh NEUSOGA_BINARY DATA_DIR}
data=${2:?usage: hash-outputs.sh NEUSOGA_BINARY DATA_DIR}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

for f in "$data"/modelnet40/*/*; do
  name=$(basename "$f")
  "$bin" run "$f" --view all --resolution 256 --out "$out/mn/$name" >/dev/null
done
ann="$data/coco/COCO-MINI/instances_val2017.json"
for img in "$data"/coco/images/val2017/*.jpg; do
  id=$((10#$(basename "$img" .jpg)))
  for seg in identity parts; do
    "$bin" run "$ann" --image-id "$id" --image "$img" --segmenter "$seg" \
      --out "$out/coco/$id-$seg" >/dev/null 2>&1 || echo "failed: coco $id $seg" >&2
  done
done
"$bin" demo --out "$out/demo" >/dev/null
# the other options' paths: a given radius, the paper's preset, the unions of parts, E = 0.5
first=$(ls "$data"/coco/images/val2017/*.jpg | head -3)
for img in $first; do
  id=$((10#$(basename "$img" .jpg)))
  for extra in "--radius 3" "--preset paper" "--segmenter parts --composition smooth-union" \
    "--segmenter parts --composition r-union" "--max-error 0.5 --degree 2"; do
    tag=$(echo "$extra" | tr -d ' -')
    # shellcheck disable=SC2086
    "$bin" run "$ann" --image-id "$id" --image "$img" $extra --out "$out/options/$id-$tag" \
      >/dev/null 2>&1 || echo "failed: coco $id $extra" >&2
  done
done

# timings differ between runs: drop them (and the segmenter's step times) before hashing
find "$out" -name '*.json' -o -name '*.jsonl' | while read -r j; do
  case "$j" in
    *report*.json)
      jq -S 'del(.timings_ms) | if .segmentation then .segmentation.steps |= map(del(.ms)) else . end' \
        "$j" >"$j.tmp" && mv "$j.tmp" "$j" ;;
  esac
done
cd "$out" && find . -type f ! -name '.neusoga-output' ! -name '*.neusoga.lock' | sort | xargs sha256sum
