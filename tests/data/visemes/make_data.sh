#!/usr/bin/env bash
# Writes the bsc-to-visemes test inputs from the shipped viseme table (run
# from this directory): poses51.txt, each viseme's ARKit pose as a frame in
# the 51 columns of conf/bsc_names_51.txt (key "pure": at full intensity,
# key "faint": at 0.4), and poses_visemes.txt, the weights they must give
# (pure: viseme v alone; faint: 0.4 of v and 0.6 of sil).  Plain awk.
set -euo pipefail
conf=../../../conf
awk '
  FNR == 1 { file++ }
  { sub(/#.*/, "") }
  NF == 0 { next }
  file == 1 { col[$1] = ++ncol; next }
  { v = ++nvis; for (i = 2; i <= NF; i++) { split($i, kv, "="); pose[v, col[kv[1]]] = kv[2] } }
  END {
    n = split("pure faint", keys, " ")
    for (k = 1; k <= n; k++) {
      scale = (keys[k] == "pure") ? 1 : 0.4
      printf "%s  [", keys[k]
      for (v = 1; v <= nvis; v++) {
        printf "\n "
        for (c = 1; c <= ncol; c++) printf " %g", scale * pose[v, c]
      }
      print " ]"
    }
  }' $conf/bsc_names_51.txt $conf/visemes_arkit.txt > poses51.txt
awk '
  { sub(/#.*/, "") }
  NF == 0 { next }
  { nvis++ }
  END {
    n = split("pure faint", keys, " ")
    for (k = 1; k <= n; k++) {
      printf "%s  [", keys[k]
      for (v = 1; v <= nvis; v++) {
        printf "\n "
        for (u = 1; u <= nvis; u++) {
          w = 0
          if (keys[k] == "pure") w = (u == v)
          else if (v == 1) w = (u == 1)
          else w = (u == v) ? 0.4 : (u == 1) ? 0.6 : 0
          printf " %g", w
        }
      }
      print " ]"
    }
  }' $conf/visemes_arkit.txt > poses_visemes.txt
