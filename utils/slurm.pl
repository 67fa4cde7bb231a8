#!/usr/bin/env perl
# utils/slurm.pl: run.pl's interface on a Slurm cluster. All jobs go in one
# job array submitted with `sbatch --wait`, so that slurm.pl returns when
# they have finished, as run.pl does.
use strict;
use warnings;
use FindBin;
use lib "$FindBin::RealBin/lib";
use LipkitJobs;
use File::Basename qw(basename dirname);
use File::Path qw(make_path);

my $usage = <<'END';
Usage: slurm.pl [options] [JOB=1:N] <log-file> <command...>
As run.pl, but each job runs as a task of one Slurm job array (sbatch --wait).
The log directory must be on a file system that the compute nodes share.
Options:
  --max-jobs-run N   tasks running at once (sbatch --array=1-N%M; default: no limit)
  --num-threads N    CPUs per task (--cpus-per-task; default 1)
  --mem SIZE         memory per task, e.g. 4G (--mem; default: the cluster's)
  --gpu N            GPUs per task (--gres=gpu:N; default 0)
  --config FILE      cluster config (default conf/slurm.conf if it exists), lines:
                       partition NAME      (--partition)
                       gpu_partition NAME  (--partition when --gpu > 0)
                       account NAME        (--account)
                       option ARG...       (more sbatch arguments, e.g. --time=4:00:00)
e.g.: slurm.pl --mem 4G JOB=1:4 exp/log/hello.JOB.log echo hello JOB
END
my $args = LipkitJobs::parse_args('slurm.pl', $usage,
    max_jobs_run => 1000000, num_threads => 1, mem => '', gpu => 0, config => '');
my %o = %{$args->{opts}};
LipkitJobs::fail "slurm.pl: --gpu expects a number, got '$o{gpu}'\n" unless $o{gpu} =~ m/^\d+$/;

my %conf = (partition => '', gpu_partition => '', account => '');
my @extra;
my $config = $o{config} ne '' ? $o{config} : (-f 'conf/slurm.conf' ? 'conf/slurm.conf' : '');
if ($config ne '') {
  open(my $fh, '<', $config) or LipkitJobs::fail "slurm.pl: cannot read config $config: $!\n";
  while (<$fh>) {
    s/#.*//; next unless m/\S/;
    my ($k, @v) = split;
    if ($k eq 'option') { push @extra, @v; }
    elsif (exists $conf{$k} && @v == 1) { $conf{$k} = $v[0]; }
    else { LipkitJobs::fail "slurm.pl: $config line $.: expected 'partition|gpu_partition|account NAME' or 'option ARGS', got: $_"; }
  }
}

my ($first, $last, $var) = @$args{qw(first last var)};
my $logt = $args->{log};
my $qdir = dirname($logt) . '/q';
make_path($qdir);
my $name = basename($logt);
$name =~ s/\Q$var\E//g if defined $var;
$name =~ s/\.log$//; $name =~ s/[^A-Za-z0-9_.-]+/_/g; $name =~ s/^[._]+|[._]+$//g;
$name = 'job' if $name eq '';

# One case per task: the command is written out for each job, so that JOB
# inside quoted words is replaced as it is by run.pl.
my $script = "$qdir/$name.sh";
open(my $sh, '>', $script) or LipkitJobs::fail "slurm.pl: cannot write $script: $!\n";
print $sh "#!/bin/bash\n# written by slurm.pl; runs task \$SLURM_ARRAY_TASK_ID\n";
print $sh "case \"\${SLURM_ARRAY_TASK_ID:-$first}\" in\n";
my @logs;
for my $job ($first .. $last) {
  my $cmd = LipkitJobs::command_line($args->{cmd}, $var, $job);
  my $log = LipkitJobs::log_name($logt, $var, $job);
  unlink $log;
  push @logs, $log;
  print $sh "$job)\n", LipkitJobs::job_script($cmd, $log), ";;\n";
}
print $sh "*) echo \"slurm.pl: no task \$SLURM_ARRAY_TASK_ID\" >&2; exit 1 ;;\nesac\n";
close $sh;

my $out = defined $var ? "$qdir/$name.%a.out" : "$qdir/$name.out";
my @sb = ('sbatch', '--wait', "--job-name=$name", "--cpus-per-task=$o{num_threads}",
          "--output=$out");
push @sb, "--mem=$o{mem}" if $o{mem} ne '';
push @sb, "--gres=gpu:$o{gpu}" if $o{gpu} > 0;
my $part = ($o{gpu} > 0 && $conf{gpu_partition} ne '') ? $conf{gpu_partition} : $conf{partition};
push @sb, "--partition=$part" if $part ne '';
push @sb, "--account=$conf{account}" if $conf{account} ne '';
if (defined $var) {
  my $throttle = $o{max_jobs_run} < $last - $first + 1 ? "%$o{max_jobs_run}" : '';
  push @sb, "--array=$first-$last$throttle";
}
push @sb, @extra, $script;
my $rc = system(@sb);
LipkitJobs::fail "slurm.pl: could not run sbatch: $!\n" if $rc == -1;

my @failed = grep { LipkitJobs::log_status($_) ne '0' } @logs;
if ($rc != 0 && !@failed) {
  LipkitJobs::fail "slurm.pl: sbatch failed (status " . ($rc >> 8) . "): @sb\n";
}
print STDERR "slurm.pl: Slurm's own output is in $qdir/$name.*.out\n" if @failed;
exit LipkitJobs::report('slurm.pl', \@failed, scalar @logs);
