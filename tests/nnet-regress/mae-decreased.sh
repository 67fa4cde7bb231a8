# Sourced by checks: fails unless the best accepted held-out MAE in curve.tsv
# ($1) is below $2 times the initial model's (epoch 0: the targets' median).
awk -F'\t' -v f="$2" '!/^#/ { if ($1 == 0) m0 = $5; else if ($7 == "accepted" && (best == "" || $5 < best)) best = $5 }
  END { print "initial held-out MAE", m0, "best", best; exit !(best != "" && best < f * m0) }' "$1"
