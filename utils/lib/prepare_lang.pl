#!/usr/bin/env perl
# utils/lib/prepare_lang.pl: the work of utils/prepare_lang.sh (see there).
# Args: <position-dependent: true|false> <dict-dir> <oov-word> <lang-dir>
use strict;
use warnings;
use File::Path qw(make_path);

my ($posdep, $dict, $oov, $lang) = @ARGV;
$posdep = $posdep eq 'true';
sub fail { print STDERR "prepare_lang.sh: @_\n"; exit 1; }

# A list file: one or more phones a line, '#' never starts a phone.
sub read_sets {
  my ($f, $required) = @_;
  my @sets;
  open(my $fh, '<', $f) or do { return [] unless $required; fail("cannot open $f: $!"); };
  while (my $l = <$fh>) {
    my @p = split ' ', $l;
    fail("$f line $.: empty line") unless @p;
    for (@p) {
      fail("$f line $.: phone '$_' may not start with # (reserved for disambiguation)") if m/^#/;
      fail("$f line $.: phone '$_' ends in _B/_E/_I/_S, which position-dependent phones add")
        if $posdep && m/_[BEIS]$/;
    }
    push @sets, \@p;
  }
  return \@sets;
}
my $sil = read_sets("$dict/silence_phones.txt", 1);
my $nonsil = read_sets("$dict/nonsilence_phones.txt", 1);
my $extra = read_sets("$dict/extra_questions.txt", 0);
fail("$dict/silence_phones.txt is empty") unless @$sil;
fail("$dict/nonsilence_phones.txt is empty") unless @$nonsil;
my (%is_sil, %seen);
for my $s (@$sil) { $is_sil{$_} = 1 for @$s; }
for my $p (map { @$_ } @$sil, @$nonsil) {
  fail("phone $p is listed twice in $dict/silence_phones.txt and nonsilence_phones.txt") if $seen{$p}++;
}
open(my $oh, '<', "$dict/optional_silence.txt") or fail("cannot open $dict/optional_silence.txt: $!");
my @os = map { split ' ' } <$oh>;
fail("$dict/optional_silence.txt: expected one phone, got " . scalar(@os)) unless @os == 1;
my $optsil = $os[0];
fail("$dict/optional_silence.txt: $optsil is not in silence_phones.txt") unless $is_sil{$optsil};
for my $q (@$extra) { for (@$q) { fail("$dict/extra_questions.txt: unknown phone $_") unless $seen{$_}; } }

# The lexicon: lexiconp.txt (word prob phones) if present, else lexicon.txt.
my @lex;   # [word, prob, [phones]]
my ($lexf, $withp) = -f "$dict/lexiconp.txt" ? ("$dict/lexiconp.txt", 1) : ("$dict/lexicon.txt", 0);
open(my $lh, '<', $lexf) or fail("cannot open $lexf: $!");
my %pron_seen;
while (my $l = <$lh>) {
  my ($w, @r) = split ' ', $l;
  fail("$lexf line $.: empty line") unless defined $w;
  my $p = 1.0;
  if ($withp) {
    $p = shift @r;
    fail("$lexf line $.: expected 'word prob phones...', got: $l")
      unless defined $p && $p =~ m/^(\d*\.?\d+([eE][-+]?\d+)?)$/ && $p > 0 && $p <= 1;
  }
  fail("$lexf line $.: word $w has no phones") unless @r;
  fail("$lexf line $.: word $w: '$w' is reserved") if $w =~ m/^(<eps>|<s>|<\/s>|#\S*)$/;
  for (@r) { fail("$lexf line $.: word $w: phone $_ is in neither silence_phones.txt nor nonsilence_phones.txt") unless $seen{$_}; }
  fail("$lexf line $.: word $w has the pronunciation '@r' twice") if $pron_seen{"$w @r"}++;
  push @lex, [$w, $p, \@r];
}
fail("$lexf is empty") unless @lex;
my %words = map { $_->[0] => 1 } @lex;
fail("the OOV word $oov is not in $lexf") unless $words{$oov};

# Position variants: a silence phone keeps its bare form too (optional
# silence between words has no position).
my @pos = $posdep ? ('_B', '_E', '_I', '_S') : ('');
sub variants { my ($p) = @_; return $posdep ? (($is_sil{$p} ? ($p) : ()), map { "$p$_" } @pos) : ($p); }
sub mark {    # the phones of one pronunciation with their positions
  my @r = @_;
  return @r unless $posdep;
  return ("$r[0]_S") if @r == 1;
  return ("$r[0]_B", (map { "${_}_I" } @r[1 .. $#r - 1]), "$r[-1]_E");
}

# Disambiguation: a pronunciation (with its position marks) shared by several
# words or that is a prefix of another gets #1, #2, ..., so that the lexicon
# transducer can be determinized.
my (%count, %prefix);
for my $e (@lex) {
  my @r = mark(@{$e->[2]});
  $count{"@r"}++;
  $prefix{join(' ', @r[0 .. $_ - 1])} = 1 for 1 .. $#r;
}
my %next;
my $max_disambig = 0;
my @lexd;
for my $e (@lex) {
  my $k = join(' ', mark(@{$e->[2]}));
  my @d;
  if ($count{$k} > 1 || $prefix{$k}) {
    my $n = ++$next{$k};
    @d = ("#$n");
    $max_disambig = $n if $n > $max_disambig;
  }
  push @lexd, [@$e, \@d];
}

my @phones = ('<eps>', map { variants($_) } map { @$_ } @$sil, @$nonsil);
my @disambig = map { "#$_" } 0 .. $max_disambig;
my %pid;
my $i = 0;
$pid{$_} = $i++ for @phones, @disambig;
my %wid;
$i = 0;
my %uniq;
my @wordlist = ('<eps>', (sort grep { !$uniq{$_}++ } map { $_->[0] } @lex), '#0', '<s>', '</s>');
$wid{$_} = $i++ for @wordlist;

make_path("$lang/phones");
sub put {    # writes the lines of @_ to a file
  my ($f, @lines) = @_;
  open(my $fh, '>', "$lang/$f") or fail("cannot write $lang/$f: $!");
  print $fh map { "$_\n" } @lines;
  close $fh or fail("cannot write $lang/$f: $!");
}
sub ids {    # symbols to ids, keeping the keywords of roots.txt
  my ($map, @s) = @_;
  return map { m/^(shared|not-shared|split|not-split)$/ ? $_ : (defined $map->{$_} ? $map->{$_} : fail("no id for $_")) } @s;
}
sub put_both {    # phones/x.txt and phones/x.int
  my ($name, @lines) = @_;
  put("phones/$name.txt", @lines);
  put("phones/$name.int", map { join(' ', ids(\%pid, split ' ', $_)) } @lines);
}

put('phones.txt', map { "$_ $pid{$_}" } @phones, @disambig);
put('words.txt', map { "$_ $wid{$_}" } @wordlist);
put('oov.txt', $oov);
put('oov.int', $wid{$oov});
my @silv = map { variants($_) } map { @$_ } @$sil;
my @nonsilv = map { variants($_) } map { @$_ } @$nonsil;
put_both('silence', @silv);
put_both('nonsilence', @nonsilv);
put_both('optional_silence', $optsil);
put_both('disambig', @disambig);
put_both('context_indep', @silv);
# Kaldi's colon-separated lists, for options such as --ci-phones.
for my $l (['silence', \@silv], ['nonsilence', \@nonsilv], ['optional_silence', [$optsil]],
           ['context_indep', \@silv]) {
  put("phones/$l->[0].csl", join(':', ids(\%pid, @{$l->[1]})));
}
my @sets = map { join(' ', map { variants($_) } @$_) } @$sil, @$nonsil;
put_both('sets', @sets);
put_both('roots', map { "shared split $_" } @sets);
my @questions = (join(' ', @silv), join(' ', @nonsilv));
if ($posdep) {
  push @questions, join(' ', @silv[grep { $silv[$_] !~ m/_[BEIS]$/ } 0 .. $#silv]);
  for my $p (@pos) { push @questions, join(' ', grep { m/\Q$p\E$/ } @silv, @nonsilv); }
}
push @questions, map { my $q = $_; join(' ', map { variants($_) } @$q) } @$extra;
put_both('extra_questions', @questions);
if ($posdep) {
  my %kind = ('_B' => 'begin', '_E' => 'end', '_I' => 'internal', '_S' => 'singleton');
  my @wb = map { [$_, $is_sil{s/_[BEIS]$//r} ? 'nonword' : $kind{substr($_, -2)}] } @silv, @nonsilv;
  put('phones/word_boundary.txt', map { "$_->[0] $_->[1]" } @wb);
  put('phones/word_boundary.int', map { "$pid{$_->[0]} $_->[1]" } @wb);
}
my @lexp = map { join(' ', $_->[0], $_->[1], mark(@{$_->[2]})) } @lexd;
put('lexiconp.txt', @lexp);
put('lexiconp.int', map { my ($w, $p, @r) = split ' '; join(' ', $wid{$w}, $p, ids(\%pid, @r)) } @lexp);
my @lexpd = map { join(' ', $_->[0], $_->[1], mark(@{$_->[2]}), @{$_->[3]}) } @lexd;
put('lexiconp_disambig.txt', @lexpd);
put('lexiconp_disambig.int', map { my ($w, $p, @r) = split ' '; join(' ', $wid{$w}, $p, ids(\%pid, @r)) } @lexpd);
my @align = ("<eps> <eps> $optsil", map { join(' ', $_->[0], $_->[0], mark(@{$_->[2]})) } @lexd);
put('phones/align_lexicon.txt', @align);
put('phones/align_lexicon.int', map { my ($w, $w2, @r) = split ' '; join(' ', $wid{$w}, $wid{$w2}, ids(\%pid, @r)) } @align);

# Kaldi's HMM topology: 3 emitting left-to-right states for each phone, 5 for
# silence with the middle three fully connected; a final non-emitting state.
my @real = map { $pid{$_} } @phones[1 .. $#phones];
my %silid = map { $pid{$_} => 1 } @silv;
my @topo = ('<Topology>', '<TopologyEntry>', '<ForPhones>', join(' ', grep { !$silid{$_} } @real), '</ForPhones>');
push @topo, map { "<State> $_ <PdfClass> $_ <Transition> $_ 0.75 <Transition> " . ($_ + 1) . " 0.25 </State>" } 0 .. 2;
push @topo, '<State> 3 </State>', '</TopologyEntry>', '<TopologyEntry>', '<ForPhones>', join(' ', grep { $silid{$_} } @real), '</ForPhones>';
push @topo, '<State> 0 <PdfClass> 0 ' . join(' ', map { "<Transition> $_ 0.25" } 0 .. 3) . ' </State>';
push @topo, map { my $s = $_; "<State> $s <PdfClass> $s " . join(' ', map { "<Transition> $_ 0.25" } 1 .. 4) . ' </State>' } 1 .. 3;
push @topo, '<State> 4 <PdfClass> 4 <Transition> 4 0.75 <Transition> 5 0.25 </State>', '<State> 5 </State>', '</TopologyEntry>', '</Topology>';
put('topo', @topo);
printf STDERR "prepare_lang.sh: %d phones, %d disambiguation symbols, %d words, %d pronunciations\n",
  scalar(@phones) - 1, scalar(@disambig), scalar(@wordlist) - 4, scalar(@lex);
