#!/usr/bin/env perl
# utils/filter_scp.pl: keeps the lines of a table whose key (field 1, or
# field N with -f N) is listed in the first field of <id-list>; with
# --exclude keeps the others. Output keeps the input's order.
use strict;
use warnings;
my $usage = "Usage: filter_scp.pl [--exclude] [-f N] <id-list> [<in-file>] > <out-file>\n" .
            "e.g.: filter_scp.pl data/dev/utt2spk data/all/text > data/dev/text\n";
my ($exclude, $field) = (0, 1);
while (@ARGV && $ARGV[0] =~ m/^-/) {
  my $o = shift @ARGV;
  if ($o eq '--exclude') { $exclude = 1; }
  elsif ($o eq '-f' && @ARGV && $ARGV[0] =~ m/^[1-9]\d*$/) { $field = shift @ARGV; }
  elsif ($o =~ m/^-f([1-9]\d*)$/) { $field = $1; }
  else { print STDERR "filter_scp.pl: bad option $o\n$usage"; exit 1; }
}
if (@ARGV < 1 || @ARGV > 2) { print STDERR $usage; exit 1; }
my $list = shift @ARGV;
open(my $fh, '<', $list) or do { print STDERR "filter_scp.pl: cannot open id list $list: $!\n"; exit 1; };
my %keep;
while (my $l = <$fh>) { my ($k) = split ' ', $l; $keep{$k} = 1 if defined $k; }
close $fh;
my $in = @ARGV ? $ARGV[0] : '-';
my $ih = \*STDIN;
$in eq '-' or open($ih, '<', $in) or do { print STDERR "filter_scp.pl: cannot open $in: $!\n"; exit 1; };
while (my $l = <$ih>) {
  my @f = split ' ', $l;
  if (@f < $field) {
    print STDERR "filter_scp.pl: $in line $.: has no field $field: $l"; exit 1;
  }
  print $l if (exists $keep{$f[$field - 1]}) != $exclude;
}
