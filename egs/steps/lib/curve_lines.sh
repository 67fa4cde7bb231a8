# steps/lib/curve_lines.sh: log lines from a trainer's curve.tsv (written by
# nnet-train-frame and nnet-regress), sourced by steps/train_nnet.sh and
# steps/train_regressor.sh (not run on its own).  curve.tsv's columns:
#   # epoch learn-rate train-loss train-acc% heldout-loss heldout-acc% status frames/s
# with "-" where a value does not exist (epoch 0, accuracy of a regressor).
# shellcheck shell=bash

# curve_rows <curve.tsv>: the number of epoch rows (0 if there is no file).
curve_rows() {
  if [ -f "$1" ]; then awk '/^[0-9]/ { n++ } END { print n + 0 }' "$1"; else echo 0; fi
}

# curve_epoch_lines <prefix> <curve.tsv> <rows-to-skip> <loss-name>: one line
# per epoch row after the first <rows-to-skip> (losses to 4 significant
# digits, accuracies to 0.1%; curve.tsv has them in full), e.g.
#   <prefix>: epoch 3: lr 0.0005, train loss 1.162 (66.7% frames right), held-out loss 2.983 (36.7%), accepted, 8617 frames/s
curve_epoch_lines() {
  awk -F'\t' -v p="$1" -v skip="$3" -v loss="$4" '
    !/^[0-9]/ { next }
    { n++ }
    n <= skip { next }
    {
      s = p ": epoch " $1 ":"
      if ($7 == "initial") {
        s = s " initial model"
      } else {
        s = s " lr " sprintf("%g", $2)
        if ($3 != "-") {
          s = s ", train " loss " " sprintf("%.4g", $3)
          if ($4 != "-") s = s " (" sprintf("%.1f", $4) "% frames right)"
        }
      }
      if ($5 != "-") {
        s = s ", held-out " loss " " sprintf("%.4g", $5)
        if ($6 != "-") s = s " (" sprintf("%.1f", $6) "%)"
      }
      if ($7 != "initial") s = s ", " $7
      if ($8 != "-") s = s ", " $8 " frames/s"
      print s
    }' "$2"
}

# curve_summary <prefix> <curve.tsv> <curve.png> <loss-name>: the best
# held-out accuracy (or, without one, the lowest held-out loss) of the epochs
# not rejected, and where the plot is.
curve_summary() {
  local png="$3"
  [ -f "$png" ] || png="none (no $3)"
  awk -F'\t' -v p="$1" -v png="$png" -v loss="$4" '
    !/^[0-9]/ || $7 == "rejected" || $5 == "-" { next }
    $6 != "-" && (!acc || $6 + 0 > best_acc) { acc = 1; best_acc = $6 + 0; acc_txt = sprintf("%.1f", $6); acc_ep = $1 }
    !lo || $5 + 0 < best_lo { lo = 1; best_lo = $5 + 0; lo_txt = sprintf("%.4g", $5); lo_ep = $1 }
    END {
      if (acc) s = "best held-out accuracy " acc_txt "% (epoch " acc_ep ")"
      else if (lo) s = "lowest held-out " loss " " lo_txt " (epoch " lo_ep ")"
      else s = "no held-out results"
      print p ": " s " of the epochs not rejected; curve plot: " png
    }' "$2"
}
