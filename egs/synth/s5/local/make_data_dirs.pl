#!/usr/bin/env perl
# local/make_data_dirs.pl: the Kaldi data directories of a synthetic corpus,
# in one pass, from the plan (local/make_plan.pl) and what the synthesis jobs
# wrote (local/synth_speaker.sh: timings and 16 kHz durations), so that no
# audio is read again. Writes <data-dir>/phones.txt and per set (train, dev,
# test) wav.scp text utt2spk spk2utt spk2gender utt2dur phones.ctm
# phone_frames.ark (and <set>_48k with --wav48-dir), tables sorted as
# utils/validate_data_dir.sh wants them; prints the seconds of audio.
use strict;
use warnings;
use FindBin;
require "$FindBin::Bin/timings_to_ctm.pl";
require "$FindBin::Bin/ctm_to_phone_frames.pl";

my $usage = "Usage: make_data_dirs.pl [--wav48-dir DIR] <plan-dir> <timings-dir> <wav16-dir> <data-dir>\n" .
  "<timings-dir> holds the jobs' <n>.txt (timings) and <n>.dur (durations).\n" .
  "e.g.: local/make_data_dirs.pl corpus/plan corpus/timings \$PWD/corpus/wav/16k data\n";
my $wav48 = '';
while (@ARGV && $ARGV[0] =~ m/^--wav48-dir=?(.*)$/) { shift @ARGV; $wav48 = $1 ne '' ? $1 : shift @ARGV; }
if (@ARGV != 4 || !defined $wav48) { print STDERR $usage; exit 1; }
my ($plan, $tdir, $wav16, $data) = @ARGV;
sub fail { print STDERR "make_data_dirs.pl: @_\n"; exit 1; }
sub lines {
  my ($f) = @_;
  open(my $h, '<', $f) or fail("cannot open $f: $!");
  return grep { m/\S/ } <$h>;
}
sub put {
  my ($f, @l) = @_;
  open(my $h, '>', $f) or fail("cannot write $f: $!");
  print $h @l;
  close $h or fail("cannot write $f: $!");
}

# Phone ids: <eps> 0, SIL 1, then the ARPAbet phones the maps use, sorted.
my %map;
my %arpa;
for my $engine (qw(espeak flite)) {
  my $f = "$FindBin::Bin/${engine}_to_arpabet.txt";
  $map{$engine} = eval { read_phone_map($f) } or fail($@);
  $arpa{$_} = 1 for grep { $_ ne 'SIL' } map { @$_ } values %{$map{$engine}};
}
my @phones = sort keys %arpa;
put("$data/phones.txt", "<eps> 0\n", "SIL 1\n", map { "$phones[$_] " . ($_ + 2) . "\n" } 0 .. $#phones);

my (@spk_order, %spk);
for (lines("$plan/speakers.txt")) {
  my ($s, $engine, $voice, $gender, $set) = split;
  fail("$plan/speakers.txt: speaker $s: unknown engine $engine") unless $map{$engine};
  push @spk_order, $s;
  $spk{$s} = { engine => $engine, gender => $gender, set => $set };
}
my %utt;
for (lines("$plan/utts.txt")) {
  my ($u, $s, undef, undef, undef, @words) = split;
  fail("$plan/utts.txt: utterance $u: speaker $s is not in speakers.txt") unless $spk{$s};
  fail("$plan/utts.txt: utterance $u appears twice") if $utt{$u};
  $utt{$u} = { spk => $s, line => join(' ', $u, @words) . "\n" };
}
opendir(my $dh, $tdir) or fail("cannot read $tdir: $!");
my @jobs = sort grep { m/^\d+\.txt$/ } readdir $dh;
closedir $dh;
for my $j (@jobs) {
  (my $d = $j) =~ s/\.txt$/.dur/;
  for (lines("$tdir/$j")) { my ($u) = split; $utt{$u}{timings} = $_ if $utt{$u}; }
  for (lines("$tdir/$d")) { my ($u, $dur) = split; $utt{$u}{dur} = $dur if $utt{$u}; }
}
for my $u (sort keys %utt) {
  fail("utterance $u has no timings in $tdir") unless defined $utt{$u}{timings};
  fail("utterance $u has no duration in $tdir") unless defined $utt{$u}{dur};
}
my %id = (SIL => 1, map { $phones[$_] => $_ + 2 } 0 .. $#phones);

my $total = 0;
for my $set (qw(train dev test)) {
  my $d = "$data/$set";
  my @spks = grep { $spk{$_}{set} eq $set } @spk_order;
  if (!@spks) {
    print STDERR "make_corpus.sh: no $set speakers\n";
    system('rm', '-rf', $d, "${d}_48k");
    next;
  }
  my %in = map { $_ => 1 } @spks;
  my @utts = sort grep { $in{$utt{$_}{spk}} } keys %utt;
  my (@ctm, @frames);
  for my $u (@utts) {
    my $e = $spk{$utt{$u}{spk}}{engine};
    my @c = eval { timings_to_ctm($map{$e}, "${e}_to_arpabet.txt", $utt{$u}{timings}) };
    fail("$tdir: $@") if $@;
    push @ctm, @c;
    # The frames from the CTM as written (3 decimals), as a reader of it sees it.
    my @segs = map { my (undef, undef, $s, $l, $p) = split; [$s, $s + $l, $id{$p}] } @c;
    push @frames, join(' ', $u, phone_frames(\@segs, $utt{$u}{dur}, 10, 25, 16000)) . "\n";
    $total += $utt{$u}{dur};
  }
  my (@spk2utt, %seen);
  for my $u (@utts) {
    my $s = $utt{$u}{spk};
    push @spk2utt, $s unless $seen{$s}++;
  }
  my %members;
  push @{$members{$utt{$_}{spk}}}, $_ for @utts;
  my %t = (
    utt2spk => [map { "$_ $utt{$_}{spk}\n" } @utts],
    text => [map { $utt{$_}{line} } @utts],
    spk2gender => [map { "$_ $spk{$_}{gender}\n" } sort @spks],
    spk2utt => [map { join(' ', $_, @{$members{$_}}) . "\n" } @spk2utt],
    utt2dur => [map { "$_ $utt{$_}{dur}\n" } @utts],
    'phones.ctm' => \@ctm,
    'phone_frames.ark' => \@frames,
  );
  for my $out ($wav48 eq '' ? ([$d, $wav16]) : ([$d, $wav16], ["${d}_48k", $wav48])) {
    my ($dir, $wav) = @$out;
    mkdir $dir unless -d $dir;
    put("$dir/$_", @{$t{$_}}) for sort keys %t;
    put("$dir/wav.scp", map { "$_ $wav/$_.wav\n" } @utts);
  }
}
printf "%.1f\n", $total;
