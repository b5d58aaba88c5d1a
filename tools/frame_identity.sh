#!/usr/bin/env bash
# Do two commits make the same videos, frame for frame? Each commit is installed (git archive,
# pip-style, not editable) into a virtualenv of its own with the same library versions (the
# newer commit's uv.lock), and each makes, into a folder of its own: every shipped preset
# (`presets export`), every profile of every container, GIF, and the timings that the
# writers treat apart (NTSC and odd rates, a timecode, rests and cards, a loop, the control
# order, the preview video, the test chart), small and short to spare the CPU. Every file is
# then decoded by Debian's ffmpeg to framemd5 (each frame's timestamps, duration, size and
# MD5) and the two trees' lists compared.
#
# Run by hand: bash tools/frame_identity.sh [BASE [NEW]]
#   BASE: default 408da8f, main just before the output/ split (the split's first parent)
#   NEW:  default HEAD
# Prints one line a file and ends with status 1 if any file BASE makes differs in NEW or is
# missing there; a file only NEW makes (a preset added since) is named, and not compared.
set -euo pipefail
cd "$(dirname "$0")/.."
REPO=$PWD
BASE=${1:-408da8f}
NEW=${2:-HEAD}
UV=$PWD/.tools/bin/uv
FFMPEG=/usr/bin/ffmpeg
PYTHON=${PYTHON:-python3}
export UV_PYTHON_DOWNLOADS=never
[ -x "$UV" ] || make .tools/bin/uv
WORK=$(mktemp -d -t afterimage-identity-XXXXXX)
trap 'rm -rf "$WORK"' EXIT
git archive "$NEW" uv.lock pyproject.toml | tar -x -C "$WORK"
"$UV" export --quiet --frozen --no-dev --no-hashes --no-emit-project --project "$WORK" \
    >"$WORK/requirements.txt"

install() {  # install COMMIT NAME: the commit's package in $WORK/NAME/venv
    local commit=$1 name=$2
    mkdir -p "$WORK/$name/src"
    git archive "$commit" | tar -x -C "$WORK/$name/src"
    "$UV" venv --quiet --python "$PYTHON" "$WORK/$name/venv"
    "$UV" pip install --quiet --python "$WORK/$name/venv/bin/python" -r "$WORK/requirements.txt"
    "$UV" pip install --quiet --python "$WORK/$name/venv/bin/python" --no-deps "$WORK/$name/src"
}

make_videos() {  # make_videos NAME: every video into $WORK/NAME/out
    local run="$WORK/$1/venv/bin/afterimage-video" out="$WORK/$1/out"
    mkdir -p "$out"
    # The shipped presets as `make videos` exports them (their own sizes and timings).
    "$run" presets export --jobs 1 --force --out "$out/presets" >/dev/null
    local small=(--text hello --text world --rules f6 --seed 3 --size 320x240 --square 12 --blur 9
        --bias-seconds 2 --trigger-seconds 1,1.5)
    local profile ext
    for pair in browser:mp4 exact:mp4 hevc:mp4 prores:mov prores-4444:mov dnxhr:mov \
        archive:mkv; do
        profile=${pair%%:*} ext=${pair##*:}
        "$run" render "${small[@]}" --profile "$profile" -o "$out/profile-$profile.$ext"
        "$run" render "${small[@]}" --profile "$profile" --fps 23.976 \
            -o "$out/ntsc-$profile.$ext"
        "$run" chart --size 640x360 --seconds 1 --profile "$profile" -o "$out/chart-$profile.$ext"
    done
    "$run" render "${small[@]}" -o "$out/sequence.gif"
    "$run" render "${small[@]}" --fps 61 -o "$out/fps61.mp4"
    "$run" render "${small[@]}" --fps 29.97 --timecode '01:00:00;00' -o "$out/timecode.mp4"
    "$run" render "${small[@]}" --fps 25 --timecode 10:00:00:00 -o "$out/timecode.mov"
    "$run" render "${small[@]}" --rest-seconds 1 --card-seconds 1 --loop 2 -o "$out/exhibition.mp4"
    "$run" render "${small[@]}" --rest-seconds 1 --card "look here" -o "$out/exhibition.mov"
    "$run" render "${small[@]}" --rest-seconds 0.5 --card-seconds 1 --profile hevc \
        -o "$out/exhibition-hevc.mp4"
    "$run" render "${small[@]}" --order normal -o "$out/control.mp4"
    "$run" render "${small[@]}" --preview-video "$out/preview.mp4" -o "$out/with-preview.mp4"
}

install "$BASE" base
install "$NEW" new
make_videos base 2>"$WORK/base/stderr" || { cat "$WORK/base/stderr"; exit 1; }
make_videos new 2>"$WORK/new/stderr" || { cat "$WORK/new/stderr"; exit 1; }

videos() { find . -type f \( -name '*.mp4' -o -name '*.mov' -o -name '*.mkv' -o -name '*.gif' \) |
    sed 's|^\./||' | sort; }
framemd5() { "$FFMPEG" -nostdin -v error -i "$1" -map 0:v -f framemd5 - | grep -v '^#'; }

differ=0
count=0
cd "$WORK/base/out"
while IFS= read -r file; do
    count=$((count + 1))
    if [ ! -e "$WORK/new/out/$file" ]; then
        echo "MISSING  $file"
        differ=1
        continue
    fi
    framemd5 "$file" >"$WORK/a.md5"
    framemd5 "$WORK/new/out/$file" >"$WORK/b.md5"
    frames=$(wc -l <"$WORK/a.md5")
    if cmp -s "$WORK/a.md5" "$WORK/b.md5" && [ "$frames" -gt 0 ]; then
        echo "same     $file ($frames frames)"
    else
        echo "DIFFERS  $file ($frames frames before, $(wc -l <"$WORK/b.md5") after)"
        differ=1
    fi
done < <(videos)
# What only NEW makes (a preset added since BASE) has nothing to be compared with: named.
added=$(cd "$WORK/new/out" && videos | while IFS= read -r file; do
    [ -e "$WORK/base/out/$file" ] || echo "$file"
done)
for file in $added; do echo "new      $file (not made by $BASE)"; done
echo "$count files from $BASE ($(git -C "$REPO" rev-parse --short "$BASE")) compared with" \
    "$NEW ($(git -C "$REPO" rev-parse --short "$NEW")), decoded by $("$FFMPEG" -version |
        head -1 | cut -d' ' -f1-3)"
if [ "$differ" -eq 0 ]; then echo "every file decodes frame-identical"; else echo "FILES DIFFER"; fi
exit "$differ"
