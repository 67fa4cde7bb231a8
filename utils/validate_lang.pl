#!/usr/bin/env perl
# utils/validate_lang.pl: checks a lang directory made by prepare_lang.sh.
use strict;
use warnings;
if (@ARGV != 1 || $ARGV[0] =~ m/^-/) {
  print STDERR "Usage: validate_lang.pl <lang-dir>\n" .
    "Checks phones.txt and words.txt (ids 0.. unique and contiguous, <eps> 0), that every\n" .
    "phones/*.int and lexicon .int file is its .txt through the symbol tables, that topo\n" .
    "covers each phone except disambiguation symbols exactly once, and the phone sets.\n" .
    "e.g.: validate_lang.pl data/lang\n";
  exit 1;
}
my $lang = $ARGV[0];
sub fail { print STDERR "validate_lang.pl: @_\n"; exit 1; }
sub lines {
  my ($f) = @_;
  open(my $fh, '<', $f) or fail("cannot open $f: $!");
  return map { [split ' '] } <$fh>;
}
sub symtab {
  my ($f) = @_;
  my (%id, %sym);
  my $n = 0;
  for my $l (lines($f)) {
    $n++;
    fail("$f line $n: expected 'symbol id'") unless @$l == 2 && $l->[1] =~ m/^\d+$/;
    fail("$f line $n: symbol $l->[0] or id $l->[1] repeated") if exists $id{$l->[0]} || exists $sym{$l->[1]};
    fail("$f line $n: id $l->[1], expected " . ($n - 1) . " (ids are contiguous from 0)") if $l->[1] != $n - 1;
    $id{$l->[0]} = $l->[1]; $sym{$l->[1]} = $l->[0];
  }
  fail("$f: <eps> must have id 0") unless defined $sym{0} && $sym{0} eq '<eps>';
  return \%id;
}
my $p = symtab("$lang/phones.txt");
my $w = symtab("$lang/words.txt");
my $kw = qr/^(shared|not-shared|split|not-split)$/;
# Compares <name>.txt with <name>.int; <cols> says which table maps each column.
sub same {
  my ($txt, $int, $cols) = @_;
  my @t = lines($txt); my @i = lines($int);
  fail("$int has " . @i . " lines, $txt has " . @t) unless @t == @i;
  for my $n (0 .. $#t) {
    my @a = @{$t[$n]}; my @b = @{$i[$n]};
    fail("$int line " . ($n + 1) . ": length differs from $txt") unless @a == @b;
    for my $k (0 .. $#a) {
      my $c = $cols->($k);
      my $want = !defined $c ? $a[$k] : ($a[$k] =~ $kw ? $a[$k] : $c->{$a[$k]});
      fail("$txt line " . ($n + 1) . ": unknown symbol $a[$k]") unless defined $want;
      fail("$int line " . ($n + 1) . ": field " . ($k + 1) . " is $b[$k], expected $want ($a[$k])") unless $b[$k] eq $want;
    }
  }
  return @t;
}
my %set;
for my $s (qw(silence nonsilence optional_silence disambig context_indep sets roots extra_questions)) {
  my @t = same("$lang/phones/$s.txt", "$lang/phones/$s.int", sub { $p });
  $set{$s} = { map { $_ => 1 } grep { $_ !~ $kw } map { @$_ } @t };
}
same("$lang/phones/align_lexicon.txt", "$lang/phones/align_lexicon.int", sub { $_[0] < 2 ? $w : $p });
for my $l ('lexiconp', 'lexiconp_disambig') {
  same("$lang/$l.txt", "$lang/$l.int", sub { $_[0] == 0 ? $w : $_[0] == 1 ? undef : $p });
}
for my $ph (keys %$p) {
  next if $ph eq '<eps>';
  my $n = ($set{silence}{$ph} ? 1 : 0) + ($set{nonsilence}{$ph} ? 1 : 0) + ($set{disambig}{$ph} ? 1 : 0);
  fail("phone $ph is in $n of phones/silence, nonsilence and disambig (expected exactly 1)") unless $n == 1;
  fail("phone $ph is in no line of phones/sets.txt") unless $set{sets}{$ph} || $set{disambig}{$ph};
}
my ($osil) = keys %{$set{optional_silence}};
fail("optional silence $osil is not a silence phone") unless $set{silence}{$osil};
open(my $th, '<', "$lang/topo") or fail("cannot open $lang/topo: $!");
my $topo = join('', <$th>);
my %cover;
while ($topo =~ m/<ForPhones>(.*?)<\/ForPhones>/sg) { $cover{$_}++ for split ' ', $1; }
my %pid_rev = reverse %$p;
for my $ph (keys %$p) {
  next if $ph eq '<eps>' || $set{disambig}{$ph};
  my $c = $cover{$p->{$ph}} // 0;
  fail("$lang/topo: phone $ph (id $p->{$ph}) is in $c topology entries, expected 1") unless $c == 1;
}
for my $id (keys %cover) {
  fail("$lang/topo: id $id is not a phone (or is a disambiguation symbol)") unless defined $pid_rev{$id} && !$set{disambig}{$pid_rev{$id}};
}
print STDERR "validate_lang.pl: $lang is a valid lang directory\n";
