#!/usr/bin/env perl
# utils/utt2spk_to_spk2utt.pl: utt2spk ("utt spk" lines) to spk2utt
# ("spk utt1 utt2 ..."), speakers in the order they first appear.
use strict;
use warnings;
if (@ARGV > 1 || (@ARGV && $ARGV[0] =~ m/^-./)) {
  print STDERR "Usage: utt2spk_to_spk2utt.pl [<utt2spk>] > <spk2utt>\n" .
               "e.g.: utt2spk_to_spk2utt.pl data/train/utt2spk > data/train/spk2utt\n";
  exit 1;
}
my $name = @ARGV ? $ARGV[0] : 'stdin';
my (%utts, @order);
while (my $line = <>) {
  my @f = split ' ', $line;
  if (@f != 2) {
    print STDERR "utt2spk_to_spk2utt.pl: $name line $.: expected 'utt spk', got: $line";
    exit 1;
  }
  push @order, $f[1] unless exists $utts{$f[1]};
  push @{$utts{$f[1]}}, $f[0];
}
print join(' ', $_, @{$utts{$_}}), "\n" for @order;
