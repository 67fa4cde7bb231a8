#!/usr/bin/env perl
# local/ctm_to_phone_frames.pl: a phone CTM to one phone id per feature frame
# (a text archive of int32 vectors: "<utt> id id ..."), the reference for
# checking alignments frame by frame.
# Frames are Kaldi's (snip-edges): frame t covers samples [t * shift, t * shift
# + length) and takes the phone at its centre; an utterance of N samples has
# 1 + floor((N - length) / shift) frames (0 if N < length).
use strict;
use warnings;
# The function is also used by local/make_data_dirs.pl (require).

# Phone ids of the frames of an utterance of $dur seconds, from its segments
# [[start, end, id], ...] (seconds, in order, covering it).
sub phone_frames {
  my ($segs, $dur, $shift_ms, $len_ms, $rate) = @_;
  my $shift = $shift_ms * $rate / 1000;
  my $len = $len_ms * $rate / 1000;
  my $n = int($dur * $rate + 0.5);
  my $frames = $n < $len ? 0 : 1 + int(($n - $len) / $shift);
  my @s = @$segs;
  my ($k, @ids) = (0);
  for my $t (0 .. $frames - 1) {
    my $c = ($t * $shift + $len / 2) / $rate;
    $k++ while $k < $#s && $s[$k][1] <= $c;
    push @ids, $s[$k][2];
  }
  return @ids;
}

sub ctm_to_phone_frames_main {
  my ($shift_ms, $len_ms, $rate) = (10, 25, 16000);
  my $usage = "Usage: ctm_to_phone_frames.pl [--frame-shift MS] [--frame-length MS] [--sample-rate HZ] <phones.txt> <utt2dur> <ctm> > frames.ark\n" .
    "e.g.: local/ctm_to_phone_frames.pl data/phones.txt data/train/utt2dur data/train/phones.ctm > data/train/phone_frames.ark\n";
  while (@ARGV && $ARGV[0] =~ m/^--(frame-shift|frame-length|sample-rate)=?(.*)$/) {
    my ($k, $v) = ($1, $2); shift @ARGV; $v = shift @ARGV if $v eq '';
    if (!defined $v || $v !~ m/^\d+(\.\d+)?$/ || $v <= 0) { print STDERR "ctm_to_phone_frames.pl: --$k expects a positive number\n$usage"; exit 1; }
    if ($k eq 'frame-shift') { $shift_ms = $v } elsif ($k eq 'frame-length') { $len_ms = $v } else { $rate = $v }
  }
  if (@ARGV != 3) { print STDERR $usage; exit 1; }
  my ($phones, $u2d, $ctm) = @ARGV;
  my $slurp = sub { my ($f) = @_; open(my $h, '<', $f) or do { print STDERR "ctm_to_phone_frames.pl: cannot open $f: $!\n"; exit 1; }; return map { [split ' '] } <$h>; };
  my %id = map { $_->[0] => $_->[1] } $slurp->($phones);
  my (@order, %segs);
  for my $l ($slurp->($ctm)) {
    my ($utt, undef, $start, $dur, $ph) = @$l;
    if (!defined $id{$ph}) { print STDERR "ctm_to_phone_frames.pl: $ctm: utterance $utt: phone $ph is not in $phones\n"; exit 1; }
    push @order, $utt unless $segs{$utt};
    push @{$segs{$utt}}, [$start, $start + $dur, $id{$ph}];
  }
  my %dur = map { $_->[0] => $_->[1] } $slurp->($u2d);
  for my $utt (@order) {
    if (!defined $dur{$utt}) { print STDERR "ctm_to_phone_frames.pl: utterance $utt is in $ctm but not in $u2d\n"; exit 1; }
    print join(' ', $utt, phone_frames($segs{$utt}, $dur{$utt}, $shift_ms, $len_ms, $rate)), "\n";
  }
}

ctm_to_phone_frames_main() unless caller;
1;
