#!/usr/bin/env perl
# local/make_text.pl: sentences for the synthetic corpus from fortune files
# (entries separated by "%" lines), normalised for the lexicon: uppercase,
# numbers spelled out, punctuation removed (apostrophes inside words kept).
# Prints one sentence a line, unique, shuffled by --seed.
use strict;
use warnings;
use List::Util qw(shuffle);
my ($seed, $min, $max) = (1, 3, 20);
my $usage = "Usage: make_text.pl [--seed N] [--min-words N] [--max-words N] <fortune-file>... > sentences\n" .
  "e.g.: make_text.pl --seed 3 /usr/share/games/fortunes/fortunes > sentences.txt\n";
while (@ARGV && $ARGV[0] =~ m/^--(seed|min-words|max-words)=?(.*)$/) {
  my ($k, $v) = ($1, $2);
  shift @ARGV;
  $v = shift @ARGV if $v eq '';
  if (!defined $v || $v !~ m/^\d+$/) { print STDERR "make_text.pl: --$k expects a number\n$usage"; exit 1; }
  if ($k eq 'seed') { $seed = $v } elsif ($k eq 'min-words') { $min = $v } else { $max = $v }
}
if (!@ARGV || $ARGV[0] =~ m/^-/) { print STDERR $usage; exit 1; }

my @ones = qw(zero one two three four five six seven eight nine ten eleven twelve
              thirteen fourteen fifteen sixteen seventeen eighteen nineteen);
my @tens = qw(x x twenty thirty forty fifty sixty seventy eighty ninety);
sub spell {    # 0 .. 999999 in words
  my ($n) = @_;
  return $ones[$n] if $n < 20;
  return $tens[int($n / 10)] . ($n % 10 ? " $ones[$n % 10]" : '') if $n < 100;
  return "$ones[int($n / 100)] hundred" . ($n % 100 ? ' ' . spell($n % 100) : '') if $n < 1000;
  return spell(int($n / 1000)) . ' thousand' . ($n % 1000 ? ' ' . spell($n % 1000) : '');
}

my (%seen, @out);
for my $f (@ARGV) {
  open(my $fh, '<:encoding(UTF-8)', $f) or do { print STDERR "make_text.pl: cannot open $f: $!\n"; exit 1; };
  local $/ = "\n%\n";
  while (my $entry = <$fh>) {
    $entry =~ s/\n%\n$//;
    $entry =~ s/^\s*--.*$//mg;            # attributions: "-- Mark Twain"
    $entry =~ s/\s+/ /g;
    for my $s (split /(?<=[.!?;:])\s+/, $entry) {
      $s =~ s/&/ and /g;
      $s =~ s/%/ percent /g;
      $s =~ s/(\d),(\d{3})\b/$1$2/g;      # 10,000
      next if $s =~ m/\d[.:\/]\d|\d(st|nd|rd|th)\b/i;   # decimals, times, dates, ordinals
      $s =~ s/\b(\d{1,6})\b/spell($1)/ge;
      next if $s =~ m/\d/;
      $s =~ s/[-\x{2013}\x{2014}\/]/ /g;
      $s =~ s/[^A-Za-z' ]//g;               # drops other punctuation and non-ASCII
      my @w = grep { $_ ne '' } map { s/^'+|'+$//gr } split ' ', uc $s;
      next if @w < $min || @w > $max;
      my $t = join(' ', @w);
      push @out, $t unless $seen{$t}++;
    }
  }
}
srand($seed);
print "$_\n" for shuffle(@out);
