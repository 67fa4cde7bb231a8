#!/usr/bin/env bash
# Reads a Rhubarb Lip Sync output file (tsv, json or xml, by its extension)
# line by line, checks it, and prints its structure: each line with its
# values replaced by placeholders (<t> a time, <s> a shape letter, <file>
# the sound file), and a run of equal lines printed once with " +" after it.
# Two files have the same structure when the outputs are equal, whatever
# their number of cues.  Line ends may be LF or CRLF (Rhubarb on Windows
# writes CRLF); they are not part of the structure.
#   rhubarb-structure.sh FILE
# Exits 1, naming the file and line, on a line of no known form, a time that
# is not digits '.' two digits, a shape other than A-H or X, a first cue not
# at 0.00, a cue that does not start where the one before ended (json, xml)
# or times that go back (tsv), a last end other than the duration (json,
# xml), or a last tsv line other than X or A.  Plain awk (mawk).
set -euo pipefail
f=$1
case "$f" in
  *.tsv) fmt=tsv ;;
  *.json) fmt=json ;;
  *.xml) fmt=xml ;;
  *) echo "rhubarb-structure.sh: $f: expected .tsv, .json or .xml" >&2; exit 1 ;;
esac
awk -v fmt="$fmt" -v file="$f" '
BEGIN { print fmt }
function fail(msg) { printf "rhubarb-structure.sh: %s:%d: %s\n", file, NR, msg > "/dev/stderr"; bad = 1; exit 1 }
function time_ok(t) { return t ~ /^[0-9]+\.[0-9][0-9]$/ }
function cs(t) { sub(/\./, "", t); return t + 0 }
# A cue: checks the shape and the times, and that it joins the one before.
function cue(start, end_, shape) {
  if (!time_ok(start) || !time_ok(end_)) fail("time not in the form 0.00: " start " " end_)
  if (shape !~ /^[A-HX]$/) fail("shape is not A-H or X: " shape)
  if (ncue == 0 && start != "0.00") fail("first cue starts at " start ", not 0.00")
  if (ncue > 0 && cs(start) != last_end) fail("cue starts at " start " but the one before ends at " last_end / 100)
  if (cs(end_) < cs(start)) fail("cue ends before it starts: " start " " end_)
  last_end = cs(end_); ncue++
}
function emit(line) {
  if (line == prev) { rep = 1; return }
  if (nout++) print prev (rep ? " +" : "")
  prev = line; rep = 0
}
{ sub(/\r$/, "") }
fmt == "tsv" {
  if ($0 !~ /^[^\t]+\t[^\t]+$/) fail("expected <time>\\t<shape>, got: " $0)
  split($0, f, "\t")
  if (!time_ok(f[1])) fail("time not in the form 0.00: " f[1])
  if (f[2] !~ /^[A-HX]$/) fail("shape is not A-H or X: " f[2])
  if (NR == 1 && f[1] != "0.00") fail("first line at " f[1] ", not 0.00")
  if (NR > 1 && cs(f[1]) < last_end) fail("time goes back: " f[1])
  last_end = cs(f[1]); last_shape = f[2]
  emit("<t>\t<s>"); next
}
fmt == "json" {
  line = $0
  if (line ~ /^    "soundFile": "([^"\\]|\\.)*",$/) { emit("    \"soundFile\": \"<file>\","); next }
  if (line ~ /^    "duration": [^ ]+$/) {
    d = line; sub(/^    "duration": /, "", d)
    if (!time_ok(d)) fail("duration not in the form 0.00: " d)
    duration = cs(d); emit("    \"duration\": <t>"); next
  }
  if (line ~ /^    \{ "start": [^,]+, "end": [^,]+, "value": "[^"]*" \},?$/) {
    s = line; sub(/^    \{ "start": /, "", s); sub(/,.*/, "", s)
    e = line; sub(/^.*"end": /, "", e); sub(/,.*/, "", e)
    v = line; sub(/^.*"value": "/, "", v); sub(/".*/, "", v)
    cue(s, e, v)
    emit("    { \"start\": <t>, \"end\": <t>, \"value\": \"<s>\" }" (line ~ /,$/ ? "," : "")); next
  }
  if (line == "{" || line == "  \"metadata\": {" || line == "  }," || line == "  \"mouthCues\": [" || line == "  ]" || line == "}") { emit(line); next }
  fail("not a line of Rhubarb json: " line)
}
fmt == "xml" {
  line = $0
  if (line ~ /^    <soundFile>[^<]*<\/soundFile>$/ || line == "    <soundFile/>") { emit("    <soundFile><file></soundFile>"); next }
  if (line ~ /^    <duration>[^<]*<\/duration>$/) {
    d = line; sub(/^    <duration>/, "", d); sub(/<.*/, "", d)
    if (!time_ok(d)) fail("duration not in the form 0.00: " d)
    duration = cs(d); emit("    <duration><t></duration>"); next
  }
  if (line ~ /^    <mouthCue start="[^"]*" end="[^"]*">[^<]*<\/mouthCue>$/) {
    s = line; sub(/^    <mouthCue start="/, "", s); sub(/".*/, "", s)
    e = line; sub(/^.* end="/, "", e); sub(/".*/, "", e)
    v = line; sub(/^.*">/, "", v); sub(/<.*/, "", v)
    cue(s, e, v)
    emit("    <mouthCue start=\"<t>\" end=\"<t>\"><s></mouthCue>"); next
  }
  if (line == "<?xml version=\"1.0\" encoding=\"utf-8\"?>" || line == "<rhubarbResult>" || line == "  <metadata>" || line == "  </metadata>" || line == "  <mouthCues>" || line == "  </mouthCues>" || line == "</rhubarbResult>") { emit(line); next }
  fail("not a line of Rhubarb xml: " line)
}
END {
  if (bad) exit 1
  if (NR == 0) { printf "rhubarb-structure.sh: %s: empty\n", file > "/dev/stderr"; exit 1 }
  if (fmt == "tsv" && last_shape != "X" && last_shape != "A") { printf "rhubarb-structure.sh: %s: last line is %s, not X or A\n", file, last_shape > "/dev/stderr"; exit 1 }
  if (fmt != "tsv" && ncue == 0) { printf "rhubarb-structure.sh: %s: no mouth cues\n", file > "/dev/stderr"; exit 1 }
  if (fmt != "tsv" && last_end != duration) { printf "rhubarb-structure.sh: %s: last cue ends at %.2f, the duration is %.2f\n", file, last_end / 100, duration / 100 > "/dev/stderr"; exit 1 }
  print prev (rep ? " +" : "")
}' "$f"
