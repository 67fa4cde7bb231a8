#!/usr/bin/env perl
# local/compare_alignments.pl: how close an alignment is to the true phone
# timings: the share of true phone boundaries that the hypothesis puts within
# 10, 20 and 40 ms, and frame-level phone accuracy (10 ms frames, compared at
# their centres).
# Both inputs are phone CTMs ("utt channel start dur phone"); the hypothesis
# may use phone ids (with --phones, e.g. from `ali-to-phones --ctm-output`) and
# word-position suffixes (_B _E _I _S), which are removed. Adjacent SILs merge.
# The two phone sequences are aligned by edit distance; a true boundary (the
# start of every phone but the first) is scored against the hypothesis phone
# aligned to it (same phone or a substitution); one with no partner is missed.
use strict;
use warnings;
my $phones = '';
my $usage = "Usage: compare_alignments.pl [--phones <phones.txt>] <ref.ctm> <hyp.ctm>\n" .
  "e.g.: local/compare_alignments.pl data/test/phones.ctm exp/tri1_ali_test/phones.ctm\n";
while (@ARGV && $ARGV[0] =~ m/^--phones=?(.*)$/) { shift @ARGV; $phones = $1 ne '' ? $1 : shift @ARGV; }
if (@ARGV != 2 || $ARGV[0] =~ m/^-/) { print STDERR $usage; exit 1; }
my ($reff, $hypf) = @ARGV;
sub fail { print STDERR "compare_alignments.pl: @_\n"; exit 1; }
my %name;
if ($phones ne '') {
  open(my $p, '<', $phones) or fail("cannot open $phones: $!");
  while (<$p>) { my ($s, $i) = split; $name{$i} = $s; }
}
sub read_ctm {    # utt => [[phone, start, end]...]
  my ($f, $map) = @_;
  open(my $h, '<', $f) or fail("cannot open $f: $!");
  my %u;
  while (my $l = <$h>) {
    my ($utt, undef, $s, $d, $ph) = split ' ', $l;
    fail("$f line $.: expected 'utt channel start dur phone', got: $l")
      unless defined $ph && $s =~ m/^[\d.]+$/ && $d =~ m/^[\d.]+$/;
    if ($map && %name) { fail("$f line $.: phone id $ph is not in $phones") unless defined $name{$ph}; $ph = $name{$ph}; }
    $ph =~ s/_[BEIS]$//;
    my $seq = $u{$utt} //= [];
    if (@$seq && $seq->[-1][0] eq 'SIL' && $ph eq 'SIL') { $seq->[-1][2] = $s + $d; next; }
    push @$seq, [$ph, $s, $s + $d];
  }
  return \%u;
}
my $ref = read_ctm($reff, 0);
my $hyp = read_ctm($hypf, 1);
my ($nb, $matched, $frames, $correct, $nutt, $missing) = (0, 0, 0, 0, 0, 0);
my @within = (0, 0, 0);
my @tol = (0.010, 0.020, 0.040);
for my $utt (sort keys %$ref) {
  my ($r, $h) = ($ref->{$utt}, $hyp->{$utt});
  if (!$h) { $missing++; next; }
  $nutt++;
  my ($n, $m) = (scalar @$r, scalar @$h);
  # Edit distance with back pointers; a substitution also costs its start
  # time difference, scaled so that all of them together stay under one edit:
  # among equally short edit paths the one closest in time wins.
  my $w = 1 / (($n + $m + 1) * ($r->[-1][2] + $h->[-1][2] + 1));
  my (@D, @B);
  $D[$_][0] = $_, $B[$_][0] = 'd' for 0 .. $n;
  $D[0][$_] = $_, $B[0][$_] = 'i' for 0 .. $m;
  for my $i (1 .. $n) {
    for my $j (1 .. $m) {
      my $sub = $D[$i - 1][$j - 1] + ($r->[$i - 1][0] eq $h->[$j - 1][0] ? 0 : 1)
                + $w * abs($r->[$i - 1][1] - $h->[$j - 1][1]);
      my ($c, $bp) = ($sub, 's');
      ($c, $bp) = ($D[$i - 1][$j] + 1, 'd') if $D[$i - 1][$j] + 1 < $c;
      ($c, $bp) = ($D[$i][$j - 1] + 1, 'i') if $D[$i][$j - 1] + 1 < $c;
      ($D[$i][$j], $B[$i][$j]) = ($c, $bp);
    }
  }
  my %partner;
  my ($i, $j) = ($n, $m);
  while ($i > 0 && $j > 0) {
    if ($B[$i][$j] eq 's') { $partner{$i - 1} = $j - 1; $i--; $j--; }
    elsif ($B[$i][$j] eq 'd') { $i--; }
    else { $j--; }
  }
  for my $k (1 .. $n - 1) {
    $nb++;
    next unless defined $partner{$k};
    $matched++;
    my $e = abs($r->[$k][1] - $h->[$partner{$k}][1]);
    for my $t (0 .. 2) { $within[$t]++ if $e <= $tol[$t] + 1e-9; }
  }
  my $end = $r->[-1][2];
  my ($a, $b) = (0, 0);
  for (my $c = 0.005; $c < $end; $c += 0.010) {
    $a++ while $a < $#$r && $r->[$a][2] <= $c;
    $b++ while $b < $#$h && $h->[$b][2] <= $c;
    $frames++;
    $correct++ if $r->[$a][0] eq $h->[$b][0];
  }
}
fail("no utterance of $reff is in $hypf") unless $nutt;
printf "utterances: %d scored, %d missing from the hypothesis\n", $nutt, $missing;
printf "boundaries: %d true, %d with an aligned hypothesis phone\n", $nb, $matched;
printf "boundaries within 10 ms: %.1f%%, 20 ms: %.1f%%, 40 ms: %.1f%%\n", map { 100 * $_ / ($nb || 1) } @within;
printf "frame phone accuracy: %.1f%% of %d frames\n", 100 * $correct / ($frames || 1), $frames;
