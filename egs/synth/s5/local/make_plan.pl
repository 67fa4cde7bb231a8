#!/usr/bin/env perl
# local/make_plan.pl: who says what in the synthetic corpus, fixed by --seed.
# Speakers are TTS voices (espeak-ng accents x variants, flite's voices), each
# with its own rate and pitch; utterances vary them a little. Speakers are
# split into train/dev/test by voice, so test voices are never trained on.
# --first-speaker K skips the first K voices of the seed's order and
# --first-sentence S the first S sentences, so a second corpus with the same
# seed (the audio-visual one) has voices and sentences of its own.
# Writes <plan-dir>/speakers.txt ("spk engine voice gender set rate pitch")
# and <plan-dir>/utts.txt ("utt spk rate pitch snr-db word...").
use strict;
use warnings;
use List::Util qw(shuffle);
my %o = (seed => 1, 'num-speakers' => 20, 'utts-per-speaker' => 10, 'first-speaker' => 0,
         'first-sentence' => 0);
my $usage = "Usage: make_plan.pl [--seed N] [--num-speakers N] [--utts-per-speaker N] [--first-speaker K]\n" .
  "                    [--first-sentence S] <sentences> <plan-dir>\n" .
  "e.g.: make_plan.pl --num-speakers 4 sentences.txt exp/plan\n";
while (@ARGV && $ARGV[0] =~ m/^--([a-z-]+)=?(.*)$/) {
  my ($k, $v) = ($1, $2);
  shift @ARGV;
  $v = shift @ARGV if $v eq '';
  if (!exists $o{$k} || !defined $v || $v !~ m/^\d+$/ || ($k !~ m/^(seed|first-speaker|first-sentence)$/ && $v < 1)) {
    print STDERR "make_plan.pl: bad option --$k\n$usage"; exit 1;
  }
  $o{$k} = $v;
}
if (@ARGV != 2) { print STDERR $usage; exit 1; }
my ($sent_file, $dir) = @ARGV;
open(my $sh, '<', $sent_file) or do { print STDERR "make_plan.pl: cannot open $sent_file: $!\n"; exit 1; };
my @sent = grep { m/\S/ } map { s/\s+$//r } <$sh>;
if (!@sent) { print STDERR "make_plan.pl: $sent_file has no sentences\n"; exit 1; }

srand($o{seed});
# espeak-ng's "en" is British English; "en-gb" is not a voice name.
my @accents = qw(en en-us en-us-nyc en-gb-scotland en-gb-x-rp en-gb-x-gbclan en-gb-x-gbcwmd en-029);
my @variants = ((map { "m$_" } 1 .. 8), (map { "f$_" } 1 .. 5));
my @espeak = shuffle(map { my $a = $_; map { [$a, $_] } @variants } @accents);
my %flite_gender = (slt => 'f', awb => 'm', rms => 'm', kal16 => 'm');
my @flite = shuffle(sort keys %flite_gender);
my @voices;
my %flite_at = (0 => 1, 5 => 1, 11 => 1, 16 => 1);
while (@espeak || @flite) {
  my $i = scalar @voices;
  if (@flite && ($flite_at{$i} || !@espeak)) {
    my $v = shift @flite;
    push @voices, ["fl-$v", 'flite', $v, $flite_gender{$v}];
  } else {
    my ($a, $v) = @{shift @espeak};
    push @voices, ["es-$a-$v", 'espeak', "$a+$v", substr($v, 0, 1)];
  }
}
my $n = $o{'num-speakers'};
if ($n + $o{'first-speaker'} > @voices) {
  printf STDERR "make_plan.pl: asked for %d speakers after the first %d, only %d voices exist\n", $n,
    $o{'first-speaker'}, scalar @voices;
  exit 1;
}
splice(@voices, 0, $o{'first-speaker'});

mkdir $dir unless -d $dir;
open(my $sp, '>', "$dir/speakers.txt") or die "make_plan.pl: cannot write $dir/speakers.txt: $!\n";
open(my $ut, '>', "$dir/utts.txt") or die "make_plan.pl: cannot write $dir/utts.txt: $!\n";
my $k = $o{'first-sentence'};
for my $i (0 .. $n - 1) {
  my ($spk, $engine, $voice, $gender) = @{$voices[$i]};
  my $set = ($i % 10 == 1) ? 'test' : ($i % 10 == 2 && $n >= 3) ? 'dev' : 'train';
  # espeak-ng: words per minute and pitch 0..99; flite: duration stretch
  # (1 = the voice's own rate) and mean F0 in Hz.
  my ($rate, $pitch) = $engine eq 'espeak'
    ? (150 + int(rand(46)), 30 + int(rand(41)))
    : (sprintf('%.3f', 0.9 + rand(0.25)), ($gender eq 'f' ? 160 + int(rand(50)) : 90 + int(rand(40))));
  print $sp "$spk $engine $voice $gender $set $rate $pitch\n";
  for my $u (1 .. $o{'utts-per-speaker'}) {
    my ($r, $p) = $engine eq 'espeak'
      ? (int($rate * (0.94 + rand(0.12)) + 0.5), $pitch - 5 + int(rand(11)))
      : (sprintf('%.3f', $rate * (0.94 + rand(0.12))), int($pitch * (0.95 + rand(0.1)) + 0.5));
    my $snr = 10 + int(rand(21));
    printf $ut "%s-%04d %s %s %s %d %s\n", $spk, $u, $spk, $r, $p, $snr, $sent[$k++ % @sent];
  }
}
close $sp; close $ut;
