# steps/lib/gmm_common.sh: pieces every GMM recipe step shares, sourced by
# steps/train_*.sh and steps/align_*.sh (not run on its own).
#
# A model directory records how its features were made, so that a later
# step (or an alignment with that model) rebuilds the same pipeline:
#   use_cmvn    true|false       per-speaker CMVN from <data>/cmvn.scp
#   cmvn_opts   apply-cmvn options
#   feat_type   raw|delta|lda    none, add-deltas, or splice-feats + final.mat
#   delta_opts  add-deltas options
#   splice_opts splice-feats options (lda)
#   final.mat   the LDA(+MLLT) matrix (lda)
# Speaker-adapted directories add trans.JOB: fMLLR transforms per speaker.
# shellcheck shell=bash

# gmm_check_files <script> <file>...: exits naming the first missing file.
gmm_check_files() {
  local me=$1 f
  shift
  for f in "$@"; do
    [ -f "$f" ] || { echo "$me: no such file $f" >&2; exit 1; }
  done
}

# gmm_split_data <data> <nj>: splits by speaker into <data>/split<nj> unless
# that split is newer than feats.scp.
gmm_split_data() {
  local data=$1 nj=$2
  if ! [ -d "$data/split$nj" ] || [ "$data/feats.scp" -nt "$data/split$nj" ]; then
    utils/split_data.sh --per-spk true "$data" "$nj"
  fi
}

# gmm_copy_feat_opts <src-dir> <dir>: the feature description files of a
# model directory (final.mat dereferenced).
gmm_copy_feat_opts() {
  local src=$1 dir=$2 f
  for f in cmvn_opts delta_opts splice_opts feat_type use_cmvn; do
    if [ -f "$src/$f" ]; then cp "$src/$f" "$dir/"; fi
  done
  if [ -f "$src/final.mat" ]; then cp -L "$src/final.mat" "$dir/final.mat"; fi
}

# gmm_feats <dir> <sdata> [<mat>]: prints the feature rspecifier (with JOB
# for the job number) of the model directory <dir>: CMVN, then deltas or
# splicing plus <mat> (default <dir>/final.mat; "none": spliced features
# without a transform, what LDA is estimated on).  Speaker transforms are
# added by gmm_add_fmllr.
gmm_feats() {
  local dir=$1 sdata=$2 mat=${3:-$1/final.mat}
  local use_cmvn cmvn_opts delta_opts splice_opts feat_type in pre=
  use_cmvn=$(cat "$dir/use_cmvn" 2>/dev/null || echo true)
  cmvn_opts=$(cat "$dir/cmvn_opts" 2>/dev/null || true)
  delta_opts=$(cat "$dir/delta_opts" 2>/dev/null || true)
  splice_opts=$(cat "$dir/splice_opts" 2>/dev/null || true)
  feat_type=$(cat "$dir/feat_type" 2>/dev/null || echo delta)
  # <in> is what the first program of the pipe reads.
  in="scp:$sdata/JOB/feats.scp"
  if $use_cmvn; then
    if [ ! -f "$sdata/1/cmvn.scp" ]; then
      echo "gmm_feats: the model in $dir uses CMVN but $sdata/1/cmvn.scp does not exist" >&2
      return 1
    fi
    pre="apply-cmvn $cmvn_opts --utt2spk=ark:$sdata/JOB/utt2spk scp:$sdata/JOB/cmvn.scp $in ark:- |"
    in="ark:-"
  fi
  case "$feat_type" in
    raw) if [ -n "$pre" ]; then echo "ark,s,cs:$pre"; else echo "$in"; fi ;;
    delta) echo "ark,s,cs:$pre add-deltas $delta_opts $in ark:- |" ;;
    lda)
      if [ "$mat" = none ]; then
        echo "ark,s,cs:$pre splice-feats $splice_opts $in ark:- |"
        return 0
      fi
      [ -f "$mat" ] || { echo "gmm_feats: feature type lda but no matrix $mat" >&2; return 1; }
      echo "ark,s,cs:$pre splice-feats $splice_opts $in ark:- | transform-feats $mat ark:- ark:- |" ;;
    *) echo "gmm_feats: feature type '$feat_type' in $dir is not supported" >&2; return 1 ;;
  esac
}

# gmm_add_fmllr <feats> <sdata> <trans-dir>: <feats> followed by the
# per-speaker transforms <trans-dir>/trans.JOB.
gmm_add_fmllr() {
  local feats=$1 sdata=$2 tdir=$3
  case "$feats" in
    *"|") ;;
    *) feats="ark,s,cs:copy-feats $feats ark:- |" ;;
  esac
  echo "$feats transform-feats --utt2spk=ark:$sdata/JOB/utt2spk ark:$tdir/trans.JOB ark:- ark:- |"
}

# gmm_text_int <lang> <sdata> <nj> <dir>: integer transcripts
# <dir>/text.JOB.int (unknown words map to <lang>/oov.int).
gmm_text_int() {
  local lang=$1 sdata=$2 nj=$3 dir=$4 oov=-1 n
  [ -f "$lang/oov.int" ] && oov=$(cat "$lang/oov.int")
  for n in $(seq "$nj"); do
    awk -v oov="$oov" 'NR == FNR { id[$1] = $2; next }
      { printf "%s", $1; for (i = 2; i <= NF; i++) printf " %s", ($i in id) ? id[$i] : oov; print "" }' \
      "$lang/words.txt" "$sdata/$n/text" > "$dir/text.$n.int"
  done
}

# gmm_like_per_iter <dir>: the frame-weighted average log-likelihood per
# frame of every iteration, from the accumulation logs, into
# <dir>/log/like_per_iter.txt (iteration, likelihood, frames), and printed.
gmm_like_per_iter() {
  local dir=$1 f it
  for f in "$dir"/log/acc.*.1.log; do
    [ -f "$f" ] || continue
    it=${f##*/acc.}; it=${it%%.*}
    cat "$dir"/log/acc."$it".*.log | awk -v it="$it" '
      /Overall avg like per frame/ { for (i = 1; i <= NF; i++) if ($i == "=") l = $(i + 1);
                                     for (i = 1; i <= NF; i++) if ($i == "over") n = $(i + 1);
                                     s += l * n; c += n }
      END { if (c > 0) printf "%d %.6f %d\n", it, s / c, c }'
  done | sort -n > "$dir/log/like_per_iter.txt"
  echo "average log-likelihood per frame by iteration (iteration like frames):"
  cat "$dir/log/like_per_iter.txt"
}

# gmm_model_summary <model>: "<pdfs> pdfs, <gaussians> Gaussians".
gmm_model_summary() {
  gmm-info "$1" 2>/dev/null | awk '/number of pdfs/ {p = $NF} /number of gaussians/ {g = $NF}
    END {print p " pdfs, " g " Gaussians"}'
}

# gmm_ali_rspec <ali-dir>: the rspecifier of that directory's alignments of
# job JOB.
gmm_ali_rspec() {
  echo "ark:gunzip -c $1/ali.JOB.gz |"
}

# The triphone steps below read these variables of the calling script:
# cmd nj dir lang sdata feats scale_opts sil_prob beam retry_beam
# max_fail_frac power.

# gmm_tree_stats <model> <ali-dir>: $dir/treeacc from the alignments of
# <ali-dir> (made with <model>) on $feats; context-independent phones from
# lang/phones/context_indep.csl.
gmm_tree_stats() {
  local mdl=$1 alidir=$2
  echo "$0: accumulating tree statistics (logs: $dir/log/acc_tree.*.log)"
  $cmd JOB=1:"$nj" "$dir/log/acc_tree.JOB.log" \
    acc-tree-stats --max-fail-frac="$max_fail_frac" --ci-phones="$(cat "$lang/phones/context_indep.csl")" "$mdl" "$feats" \
      "$(gmm_ali_rspec "$alidir")" "$dir/JOB.treeacc"
  $cmd "$dir/log/sum_tree_acc.log" sum-tree-stats "$dir/treeacc" "$dir"/*.treeacc
  rm "$dir"/*.treeacc
}

# gmm_build_tree <num-leaves> <num-gauss> <cluster-thresh>: questions from
# $dir/treeacc (plus lang's extra questions), the tree, and $dir/1.mdl with
# one Gaussian per leaf mixed up to <num-gauss>.
gmm_build_tree() {
  local numleaves=$1 numgauss=$2 cthresh=$3
  echo "$0: questions and a tree of up to $numleaves leaves (logs: $dir/log/{questions,compile_questions,build_tree,init_model,mixup}.log)"
  $cmd "$dir/log/questions.log" \
    cluster-phones "$dir/treeacc" "$lang/phones/sets.int" "$dir/questions.int"
  if [ -f "$lang/phones/extra_questions.int" ]; then
    cat "$lang/phones/extra_questions.int" >> "$dir/questions.int"
  fi
  $cmd "$dir/log/compile_questions.log" \
    compile-questions "$lang/topo" "$dir/questions.int" "$dir/questions.qst"
  $cmd "$dir/log/build_tree.log" \
    build-tree --max-leaves="$numleaves" --cluster-thresh="$cthresh" \
      "$dir/treeacc" "$lang/phones/roots.int" "$dir/questions.qst" "$lang/topo" "$dir/tree"
  $cmd "$dir/log/init_model.log" \
    gmm-init-model --write-occs="$dir/1.occs" "$dir/tree" "$dir/treeacc" "$lang/topo" "$dir/1.mdl"
  $cmd "$dir/log/mixup.log" \
    gmm-mixup --mix-up="$numgauss" "$dir/1.mdl" "$dir/1.occs" "$dir/1.mdl"
  rm "$dir/treeacc"
  echo "$0: initial model $dir/1.mdl: $(gmm_model_summary "$dir/1.mdl")"
}

# gmm_convert_ali <old-model> <ali-dir>: the alignments of <ali-dir> moved
# to $dir/1.mdl and $dir/tree, into $dir/ali.JOB.gz.
gmm_convert_ali() {
  local mdl=$1 alidir=$2
  echo "$0: converting the alignments of $alidir to the new tree (logs: $dir/log/convert.*.log)"
  $cmd JOB=1:"$nj" "$dir/log/convert.JOB.log" \
    convert-ali --max-fail-frac="$max_fail_frac" "$mdl" "$dir/1.mdl" "$dir/tree" \
      "$(gmm_ali_rspec "$alidir")" "ark:| gzip -c > $dir/ali.JOB.gz"
}

# gmm_align_pass <model> <log-name> <feats> <ali-wspec>: forced alignment
# of $sdata's transcripts ($dir/text.JOB.int) with <model> and $dir/tree.
gmm_align_pass() {
  local mdl=$1 name=$2 f=$3 out=$4
  $cmd JOB=1:"$nj" "$dir/log/$name.JOB.log" \
    gmm-align $scale_opts --optional-silence="$(cat "$lang/phones/optional_silence.int")" \
      --sil-prob="$sil_prob" --beam="$beam" --retry-beam="$retry_beam" \
      --max-fail-frac="$max_fail_frac" "$dir/tree" "$mdl" "$lang/phones/align_lexicon.int" \
      "$f" "ark:$dir/text.JOB.int" "$out"
}

# gmm_em_pass <x> <num-gauss>: statistics of $dir/<x>.mdl on $feats and the
# alignments in $dir, re-estimation into $dir/<x+1>.mdl (with the Gaussians
# mixed up to <num-gauss>) and its occupancies.
gmm_em_pass() {
  local x=$1 numgauss=$2
  $cmd JOB=1:"$nj" "$dir/log/acc.$x.JOB.log" \
    gmm-acc-stats-ali --max-fail-frac="$max_fail_frac" "$dir/$x.mdl" "$feats" \
      "$(gmm_ali_rspec "$dir")" "$dir/$x.JOB.acc"
  $cmd "$dir/log/update.$x.log" \
    gmm-est --write-occs="$dir/$((x + 1)).occs" --mix-up="$numgauss" --power="$power" \
      "$dir/$x.mdl" "gmm-sum-accs - $dir/$x.*.acc |" "$dir/$((x + 1)).mdl"
  rm -f "$dir/$x.mdl" "$dir"/$x.*.acc "$dir/$x.occs"
}

# gmm_finish <x> <what>: final.mdl and final.occs point to iteration <x>;
# the likelihood table; a summary line.
gmm_finish() {
  local x=$1 what=$2
  ( cd "$dir" && rm -f final.mdl final.occs && ln -s "$x.mdl" final.mdl && ln -s "$x.occs" final.occs )
  gmm_like_per_iter "$dir"
  echo "$0: done training $what in $dir ($(gmm_model_summary "$dir/final.mdl"))"
}

# gmm_check_nj <ali-dir>: the alignment directory's job count equals $nj
# (its alignments are read job by job).
gmm_check_nj() {
  local oldnj
  oldnj=$(cat "$1/num_jobs")
  if [ "$oldnj" -ne "$nj" ]; then
    echo "$0: $1 has $oldnj jobs, --nj is $nj; they must match" >&2
    exit 1
  fi
}

# gmm_update_fmllr <model> <log-name>: fMLLR transforms estimated with
# <model> on $feats (already adapted by $dir/trans.JOB) and the alignments
# in $dir, composed with $dir/trans.JOB in its place ($fmllr_opts are
# gmm-est-fmllr's options).
gmm_update_fmllr() {
  local mdl=$1 name=$2
  # shellcheck disable=SC2086
  $cmd JOB=1:"$nj" "$dir/log/$name.JOB.log" \
    gmm-est-fmllr $fmllr_opts --max-fail-frac="$max_fail_frac" --spk2utt=ark:"$sdata/JOB/spk2utt" "$mdl" \
      "$feats" "$(gmm_ali_rspec "$dir")" "ark:$dir/tmp_trans.JOB" '&&' \
    compose-transforms --b-is-affine=true "ark:$dir/tmp_trans.JOB" "ark:$dir/trans.JOB" \
      "ark:$dir/composed_trans.JOB" '&&' \
    mv "$dir/composed_trans.JOB" "$dir/trans.JOB" '&&' rm "$dir/tmp_trans.JOB"
}

# gmm_tri_setup <extra-file>...: what every triphone training step does
# after reading its six arguments ($numleaves $totgauss $data $lang $alidir
# $dir): checks the inputs (and any extra files), the leaf and Gaussian
# counts and the job count, then makes $dir, splits $data into $sdata and
# sets $numgauss and $incgauss for the mixing-up schedule.
gmm_tri_setup() {
  gmm_check_files "$0" "$data/feats.scp" "$data/text" "$lang/topo" "$lang/words.txt" \
    "$lang/phones/align_lexicon.int" "$lang/phones/optional_silence.int" \
    "$lang/phones/sets.int" "$lang/phones/roots.int" "$lang/phones/context_indep.csl" \
    "$alidir/final.mdl" "$alidir/ali.1.gz" "$@"
  if ! [ "$numleaves" -ge 1 ] 2>/dev/null; then
    echo "$0: <num-leaves> must be a positive integer, got '$numleaves'" >&2
    exit 1
  fi
  if ! [ "$totgauss" -ge "$numleaves" ] 2>/dev/null; then
    echo "$0: <tot-gauss> must be an integer >= <num-leaves>, got '$totgauss'" >&2
    exit 1
  fi
  gmm_check_nj "$alidir"
  mkdir -p "$dir/log"
  echo "$nj" > "$dir/num_jobs"
  sdata=$data/split$nj
  gmm_split_data "$data" "$nj"
  numgauss=$numleaves
  incgauss=$(( (totgauss - numgauss) / max_iter_inc ))
}

# gmm_tree_stages: stages -4 to -1 of a triphone step: tree statistics on
# $feats with the alignments of $alidir, the tree and initial model,
# converted alignments and integer transcripts.
gmm_tree_stages() {
  # (if, not &&: errexit does not apply inside a function called from a list)
  if [ "$stage" -le -4 ]; then gmm_tree_stats "$alidir/final.mdl" "$alidir"; fi
  if [ "$stage" -le -3 ]; then gmm_build_tree "$numleaves" "$numgauss" "$cluster_thresh"; fi
  if [ "$stage" -le -2 ]; then gmm_convert_ali "$alidir/final.mdl" "$alidir"; fi
  if [ "$stage" -le -1 ]; then gmm_text_int "$lang" "$sdata" "$nj" "$dir"; fi
}
