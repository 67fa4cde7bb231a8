#!/usr/bin/env perl
# utils/spk2utt_to_utt2spk.pl: spk2utt ("spk utt1 utt2 ...") to utt2spk
# ("utt spk"), in the order of the input.
use strict;
use warnings;
if (@ARGV > 1 || (@ARGV && $ARGV[0] =~ m/^-./)) {
  print STDERR "Usage: spk2utt_to_utt2spk.pl [<spk2utt>] > <utt2spk>\n" .
               "e.g.: spk2utt_to_utt2spk.pl data/train/spk2utt > data/train/utt2spk\n";
  exit 1;
}
my $name = @ARGV ? $ARGV[0] : 'stdin';
while (my $line = <>) {
  my ($spk, @utts) = split ' ', $line;
  if (!@utts) {
    print STDERR "spk2utt_to_utt2spk.pl: $name line $.: expected 'spk utt1 [utt2 ...]', got: $line";
    exit 1;
  }
  print "$_ $spk\n" for @utts;
}
