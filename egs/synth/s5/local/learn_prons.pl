#!/usr/bin/env perl
# local/learn_prons.pl: pronunciation variants learnt from the training
# utterances' true phone sequences. A TTS engine says a word its own way
# (espeak-ng's accents, reductions of function words in context, flite's
# post-lexical rules), which CMUdict's pronunciation may not match; the
# aligner can then only place the lexicon's phones, and the boundaries of
# phones the engine did not say cannot be right.
# For each utterance the true phones (silence removed) are cut into one
# segment per word, by dynamic programming over all cuts, minimising the
# edit distance of each segment to the closest lexicon pronunciation of its
# word (on ties, the cut with more words said as the lexicon has them).
# A segment that differs from every pronunciation of its word, by at most
# --max-edit-frac of that pronunciation's length, seen --min-count times or
# more, becomes a new pronunciation. Only training data is read,
# so test voices are scored with what training taught.
# Writes the lexicon (old entries and the variants, sorted) to stdout and a
# summary to stderr.
use strict;
use warnings;
my ($min_count, $max_frac) = (1, 0.5);
my $usage = "Usage: learn_prons.pl [--min-count N] [--max-edit-frac F] <lexicon.txt> <text> <phones.ctm>\n" .
  "e.g.: local/learn_prons.pl data/local/dict/lexicon.txt data/train/text data/train/phones.ctm > lexicon_new.txt\n";
while (@ARGV && $ARGV[0] =~ m/^--/) {
  my $o = shift @ARGV;
  if ($o =~ m/^--min-count=?(.*)$/) { $min_count = $1 ne '' ? $1 : shift @ARGV; }
  elsif ($o =~ m/^--max-edit-frac=?(.*)$/) { $max_frac = $1 ne '' ? $1 : shift @ARGV; }
  else { print STDERR "learn_prons.pl: unknown option $o\n$usage"; exit 1; }
}
if (@ARGV != 3) { print STDERR $usage; exit 1; }
my ($lexf, $textf, $ctmf) = @ARGV;
sub fail { print STDERR "learn_prons.pl: @_\n"; exit 1; }
fail("--min-count must be a positive integer") unless $min_count =~ m/^[1-9][0-9]*$/;
fail("--max-edit-frac must be a number in [0, 1]") unless $max_frac =~ m/^[0-9.]+$/ && $max_frac <= 1;

my (%prons, @lex_lines);
open(my $lh, '<', $lexf) or fail("cannot open $lexf: $!");
while (my $l = <$lh>) {
  chomp $l;
  my ($w, @p) = split ' ', $l;
  next unless defined $w;
  fail("$lexf line $.: a word without phones") unless @p;
  push @{$prons{$w}}, \@p;
  push @lex_lines, join(' ', $w, @p);
}
my %truth;    # utt => [phones], silence removed
open(my $ch, '<', $ctmf) or fail("cannot open $ctmf: $!");
while (my $l = <$ch>) {
  my ($u, $c, $s, $d, $p) = split ' ', $l;
  fail("$ctmf line $.: expected '<utt> <channel> <start> <dur> <phone>'") unless defined $p;
  push @{$truth{$u}}, $p unless $p eq 'SIL' || $p eq 'SPN';
}

sub edit_distance {
  my ($a, $b) = @_;
  my @prev = (0 .. @$b);
  for my $i (1 .. @$a) {
    my @cur = ($i);
    for my $j (1 .. @$b) {
      my $sub = $prev[$j - 1] + ($a->[$i - 1] eq $b->[$j - 1] ? 0 : 1);
      my $del = $prev[$j] + 1;
      my $ins = $cur[$j - 1] + 1;
      my $m = $sub < $del ? $sub : $del;
      push @cur, $m < $ins ? $m : $ins;
    }
    @prev = @cur;
  }
  return $prev[-1];
}

my (%count, $utts, $skipped);
open(my $th, '<', $textf) or fail("cannot open $textf: $!");
UTT: while (my $l = <$th>) {
  my ($u, @words) = split ' ', $l;
  next unless defined $u && @words;
  my $ref = $truth{$u};
  unless ($ref) { $skipped++; next; }
  for my $w (@words) { unless ($prons{$w}) { $skipped++; next UTT; } }
  my $n = @$ref;
  # best[w][k]: cost of cutting ref[0..k) among the first w words.
  my @best = ([0, (1e9) x $n]);
  my @back;
  for my $w (0 .. $#words) {
    my $maxlen = 0;
    for my $p (@{$prons{$words[$w]}}) { $maxlen = @$p if @$p > $maxlen; }
    $maxlen += 3;
    my @row = (1e9) x ($n + 1);
    for my $j (0 .. $n) {
      next if $best[$w][$j] >= 1e9;
      for my $k ($j .. ($j + $maxlen < $n ? $j + $maxlen : $n)) {
        my @seg = @$ref[$j .. $k - 1];
        my $c = 1e9;
        for my $p (@{$prons{$words[$w]}}) {
          my $e = edit_distance($p, \@seg);
          $c = $e if $e < $c;
        }
        # Between cuts of equal edit distance, the one that leaves more
        # words exactly as the lexicon has them (the differences gathered
        # in fewer words).
        $c = 1000 * $c + ($c > 0 ? 1 : 0);
        if ($best[$w][$j] + $c < $row[$k]) { $row[$k] = $best[$w][$j] + $c; $back[$w + 1][$k] = $j; }
      }
    }
    push @best, \@row;
  }
  next if $best[@words][$n] >= 1e9;
  $utts++;
  my $k = $n;
  for (my $w = @words; $w >= 1; $w--) {
    my $j = $back[$w][$k];
    my @seg = @$ref[$j .. $k - 1];
    $k = $j;
    next unless @seg;
    my $word = $words[$w - 1];
    my ($known, $closest) = (0, 1e9);
    for my $p (@{$prons{$word}}) {
      my $e = edit_distance($p, \@seg);
      $known = 1 if $e == 0;
      $closest = $e if $e < $closest;
    }
    next if $known;
    my $len = 0;
    for my $p (@{$prons{$word}}) { $len = @$p if @$p > $len; }
    next if $closest > $max_frac * $len;
    $count{join(' ', $word, @seg)}++;
  }
}
my @new = grep { $count{$_} >= $min_count } sort keys %count;
my %seen;
print "$_\n" for grep { !$seen{$_}++ } sort(@lex_lines, @new);
printf STDERR "learn_prons.pl: %d utterances cut into words (%d skipped), %d new pronunciations of %d words seen\n",
  $utts // 0, $skipped // 0, scalar @new, scalar(keys %{{ map { (split ' ', $_)[0] => 1 } @new }});
