#!/usr/bin/env perl
# local/timings_to_ctm.pl: engine phone timings to a CTM of ARPAbet phones.
# Input lines: <utt> <end-seconds> <phone> <start-seconds> <phone> <start> ...
# (engine phones in order; each ends where the next starts, the last at
# <end-seconds>). Output: "<utt> 1 <start> <duration> <phone>" in seconds with
# 3 decimals, covering 0 .. <end-seconds> without gaps: time before the first
# phone and engine pauses (phones starting with '_', or mapped to SIL) are
# SIL, adjacent SILs merge, a phone mapped to "-" lengthens the one before
# it, and a phone mapped to k ARPAbet phones is split into k equal parts.
use strict;
use warnings;
# The functions are also used by local/make_data_dirs.pl (require).

# Reads a phone map: engine phone -> [ARPAbet phones] ([] for "-").
sub read_phone_map {
  my ($file) = @_;
  open(my $th, '<', $file) or die "timings_to_ctm.pl: cannot open $file: $!\n";
  my %map;
  while (my $l = <$th>) {
    $l =~ s/(^|\s)#\s.*//;
    next if $l =~ m/^#/ || $l !~ m/\S/;
    my ($e, @a) = split ' ', $l;
    $map{$e} = [grep { $_ ne '-' } @a];
  }
  return \%map;
}

# One timings line to CTM lines ("<utt> 1 <start> <dur> <phone>\n"); dies
# with a message naming the utterance on a bad line. $mapname names the map.
sub timings_to_ctm {
  my ($map, $mapname, $l) = @_;
  my ($utt, $end, @pt) = split ' ', $l;
  return () unless defined $utt;
  if (!defined $end || $end !~ m/^\d*\.?\d+$/ || @pt % 2) {
    die "expected '<utt> <end> (<phone> <start>)...'\n";
  }
  my @seg;    # [phone, start, end] in milliseconds
  my $end_ms = int($end * 1000 + 0.5);
  for (my $i = 0; $i < @pt; $i += 2) {
    my ($ph, $s) = @pt[$i, $i + 1];
    my $e = $i + 2 < @pt ? $pt[$i + 3] : $end;
    my ($s_ms, $e_ms) = (int($s * 1000 + 0.5), int($e * 1000 + 0.5));
    if ($e_ms < $s_ms || $e_ms > $end_ms) {
      die "utterance $utt: phone $ph at $s..$e is out of order or past the end $end\n";
    }
    my @arpa;
    if ($ph =~ m/^_/) { @arpa = ('SIL'); }
    elsif (exists $map->{$ph}) { @arpa = @{$map->{$ph}}; }
    else { die "utterance $utt: phone '$ph' is not in $mapname\n"; }
    if (!@arpa) {    # no phone of its own: its time goes to the phone before
      if (@seg) { $seg[-1][2] = $e_ms; } else { push @seg, ['SIL', $s_ms, $e_ms]; }
      next;
    }
    my $k = scalar @arpa;
    for my $j (0 .. $k - 1) {
      push @seg, [$arpa[$j], $s_ms + int(($e_ms - $s_ms) * $j / $k), $s_ms + int(($e_ms - $s_ms) * ($j + 1) / $k)];
    }
  }
  unshift @seg, ['SIL', 0, $seg[0][1]] if @seg && $seg[0][1] > 0;
  @seg = (['SIL', 0, $end_ms]) unless @seg;
  my @out;
  for my $s (@seg) {
    next if $s->[2] <= $s->[1] && @out;    # zero-length phones vanish
    if (@out && $out[-1][0] eq 'SIL' && $s->[0] eq 'SIL') { $out[-1][2] = $s->[2]; next; }
    push @out, [@$s];
  }
  $out[-1][2] = $end_ms;
  return map { sprintf("%s 1 %.3f %.3f %s\n", $utt, $_->[1] / 1000, ($_->[2] - $_->[1]) / 1000, $_->[0]) } @out;
}

sub timings_to_ctm_main {
  my $usage = "Usage: timings_to_ctm.pl <map> < timings > phones.ctm\n" .
    "e.g.: local/timings_to_ctm.pl local/espeak_to_arpabet.txt < exp/timings.txt > data/train/phones.ctm\n";
  if (@ARGV != 1 || $ARGV[0] =~ m/^-/) { print STDERR $usage; exit 1; }
  my $map = eval { read_phone_map($ARGV[0]) } or do { print STDERR $@; exit 1; };
  my $bad = 0;
  while (my $l = <STDIN>) {
    my @ctm = eval { timings_to_ctm($map, $ARGV[0], $l) };
    if ($@) {
      my $m = $@;
      $m = "line $.: $m" if $m =~ m/^expected/;
      print STDERR "timings_to_ctm.pl: $m"; $bad = 1; next;
    }
    print @ctm;
  }
  exit $bad;
}

timings_to_ctm_main() unless caller;
1;
