#!/usr/bin/env perl
# local/espeak_to_arpabet.pl: pronunciations from espeak-ng phoneme strings.
# Reads lines "<word> <espeak -x --sep=_ output...>" and prints
# "<word> <ARPAbet phones>" through local/espeak_to_arpabet.txt.
use strict;
use warnings;
use FindBin;
my $usage = "Usage: espeak_to_arpabet.pl [<table>] < <word-espeak-lines> > <lexicon>\n" .
  "e.g.: echo \"HELLO h_\@_l_'oU\" | local/espeak_to_arpabet.pl\n";
if (@ARGV > 1 || (@ARGV && $ARGV[0] =~ m/^-/)) { print STDERR $usage; exit 1; }
my $table = @ARGV ? $ARGV[0] : "$FindBin::Bin/espeak_to_arpabet.txt";
open(my $th, '<', $table) or do { print STDERR "espeak_to_arpabet.pl: cannot open $table: $!\n"; exit 1; };
my %map;
while (my $l = <$th>) {
  $l =~ s/(^|\s)#\s.*//;   # comments start with "# " (the mnemonics t# a# I# w# contain '#')
  next if $l =~ m/^#/ || $l !~ m/\S/;
  my ($e, @a) = split ' ', $l;
  $map{$e} = [grep { $_ ne '-' } @a];
}
my $bad = 0;
while (my $l = <STDIN>) {
  my ($w, @s) = split ' ', $l;
  next unless defined $w;
  my @out;
  for my $ph (map { split /_/ } @s) {
    $ph =~ s/['",]//g;
    next if $ph eq '';
    if (!exists $map{$ph}) {
      print STDERR "espeak_to_arpabet.pl: word $w: espeak phoneme '$ph' is not in $table\n";
      $bad = 1; next;
    }
    push @out, @{$map{$ph}};
  }
  if (!@out) { print STDERR "espeak_to_arpabet.pl: word $w: no phones\n"; $bad = 1; next; }
  print "$w @out\n";
}
exit $bad;
