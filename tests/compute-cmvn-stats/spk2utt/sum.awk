# Reads Kaldi text stats per utterance (first file) and per speaker (second
# file); checks that each speaker's stats are the sum of its utterances'.
BEGIN { while ((getline l < spk2utt) > 0) { n = split(l, f, " "); for (i = 2; i <= n; i++) spk[f[i]] = f[1] } }
function parse(line, key, r,   n, f, i, c) {
  gsub(/[\[\]]/, " ", line); n = split(line, f, " "); c = 0
  for (i = 1; i <= n; i++) { val[key, r, c] = f[i]; c++ }
  ncols = c
}
FNR == 1 { file++ }
/\[/ { key = $1; sub(/^[^ ]+ +/, ""); r = 0; if ($0 ~ /^ *\[ *$/) next }
{ line = $0; if (line ~ /^ *$/) next
  if (file == 1) { parse(line, "u", r); for (c = 0; c < ncols; c++) sum[spk[key], r, c] += val["u", r, c] }
  else { parse(line, "s", r); for (c = 0; c < ncols; c++) { want = sum[key, r, c]; got = val["s", r, c]; d = want - got; if (d < 0) d = -d; m = (want < 0 ? -want : want); if (d > 1e-6 * m + 1e-6) { print "speaker " key " row " r " col " c ": want " want " got " got; bad = 1 } checked++ } }
  r++ }
END { if (checked == 0) { print "nothing checked"; exit 1 } exit bad }
