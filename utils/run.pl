#!/usr/bin/env perl
# utils/run.pl: runs a command, or an array of jobs, on this machine.
use strict;
use warnings;
use FindBin;
use lib "$FindBin::RealBin/lib";
use LipkitJobs;
use POSIX qw(:sys_wait_h);

my $ncpu = `nproc 2>/dev/null` || 1;
chomp $ncpu;
my $usage = <<"END";
Usage: run.pl [options] [JOB=1:N] <log-file> <command...>
Runs <command> with JOB replaced by 1..N (in the command and the log name),
at most --max-jobs-run at a time. Each log starts with the command and ends
with its exit status and elapsed time. Exits 1 if any job failed, naming the
failed logs. A word with spaces is passed as one argument; escape pipes and
redirections (\\| \\>) so that they reach the job's shell.
Options:
  --max-jobs-run N   jobs at once (default: $ncpu, the number of CPUs)
  --num-threads N    threads per job (accepted for slurm.pl compatibility)
  --mem SIZE         memory per job (accepted for slurm.pl compatibility)
  --gpu N            GPUs per job (accepted for slurm.pl compatibility)
  --config FILE      slurm.pl's cluster config (accepted and ignored)
e.g.: run.pl JOB=1:4 exp/log/hello.JOB.log echo hello JOB
END
my $args = LipkitJobs::parse_args('run.pl', $usage,
    max_jobs_run => $ncpu, num_threads => 1, mem => '', gpu => 0, config => '');

my (%running, %failed);   # pid => [job, log]; job => log
my $total = $args->{last} - $args->{first} + 1;
my $reap = sub {
  my $pid = waitpid(-1, 0);
  return if $pid <= 0;
  my $j = delete $running{$pid};
  $failed{$j->[0]} = $j->[1] if $? != 0;
};
for my $job ($args->{first} .. $args->{last}) {
  $reap->() while keys(%running) >= $args->{opts}{max_jobs_run};
  my $cmd = LipkitJobs::command_line($args->{cmd}, $args->{var}, $job);
  my $log = LipkitJobs::log_name($args->{log}, $args->{var}, $job);
  my $pid = fork();
  LipkitJobs::fail "run.pl: fork failed: $!\n" unless defined $pid;
  if ($pid == 0) {
    exec('bash', '-c', LipkitJobs::job_script($cmd, $log)) or POSIX::_exit(127);
  }
  $running{$pid} = [$job, $log];
}
$reap->() while keys %running;
my @failed = map { $failed{$_} } sort { $a <=> $b } keys %failed;
exit LipkitJobs::report('run.pl', \@failed, $total);
