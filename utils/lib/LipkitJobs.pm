# utils/lib/LipkitJobs.pm: what run.pl and slurm.pl share: their common
# arguments, the JOB=1:N range, how a command line is rebuilt for bash, and
# the bash text that runs one job and writes its log.
package LipkitJobs;
use strict;
use warnings;
use File::Basename qw(dirname);
use File::Path qw(make_path);

# Usage and input errors exit 1 (die would exit 255).
sub fail { print STDERR @_; exit 1; }

# Parses "[options] [VAR=a:b] log command..." from @ARGV. Returns a hash with
# opts (option name => value), var, first, last, log and cmd (array ref).
sub parse_args {
  my ($prog, $usage, %known) = @_;
  my %opts = %known;
  while (@ARGV && $ARGV[0] =~ m/^--/) {
    my $a = shift @ARGV;
    if ($a eq '--help') { print $usage; exit 0; }
    my ($name, $val);
    if ($a =~ m/^--([^=]+)=(.*)$/s) { ($name, $val) = ($1, $2); }
    else {
      $name = substr($a, 2);
      fail "$prog: option $a needs a value\n$usage" unless @ARGV;
      $val = shift @ARGV;
    }
    $name =~ s/-/_/g;
    fail "$prog: unknown option --$name\n$usage" unless exists $opts{$name};
    $opts{$name} = $val;
  }
  my %r = (opts => \%opts, var => undef, first => 1, last => 1);
  if (@ARGV && $ARGV[0] =~ m/^([A-Za-z_][A-Za-z0-9_]*)=(\d+):(\d+)$/) {
    @r{qw(var first last)} = ($1, $2, $3);
    shift @ARGV;
    fail "$prog: bad job range $1=$2:$3 (first > last)\n" if $2 > $3;
  } elsif (@ARGV && $ARGV[0] =~ m/^[A-Za-z_][A-Za-z0-9_]*=\S*:/) {
    fail "$prog: bad job range '$ARGV[0]' (expected e.g. JOB=1:4)\n";
  }
  fail $usage if @ARGV < 2;
  $r{log} = shift @ARGV;
  $r{cmd} = [@ARGV];
  if (defined $r{var} && index($r{log}, $r{var}) < 0) {
    fail "$prog: the log name '$r{log}' must contain $r{var}, one log per job\n";
  }
  if ($opts{max_jobs_run} !~ m/^[1-9]\d*$/) {
    fail "$prog: --max-jobs-run expects a positive integer, got '$opts{max_jobs_run}'\n";
  }
  if ($opts{num_threads} !~ m/^[1-9]\d*$/) {
    fail "$prog: --num-threads expects a positive integer, got '$opts{num_threads}'\n";
  }
  return \%r;
}

sub shell_quote {
  my ($s) = @_;
  $s =~ s/'/'\\''/g;
  return "'$s'";
}

# As Kaldi does: a word without whitespace goes to bash as it is (so "|",
# ">" and "ark:- |" work), a word with whitespace is quoted as one argument.
sub command_line {
  my ($args, $var, $job) = @_;
  my @words;
  for my $w (@$args) {
    my $x = $w;
    $x =~ s/\Q$var\E/$job/g if defined $var;
    push @words, ($x =~ m/^\S+$/) ? $x : shell_quote($x);
  }
  return join(' ', @words);
}

sub log_name {
  my ($log, $var, $job) = @_;
  my $x = $log;
  $x =~ s/\Q$var\E/$job/g if defined $var;
  make_path(dirname($x)) unless -d dirname($x);
  return $x;
}

# Bash text that writes the header, runs the command with its stdout and
# stderr in the log, and ends the log with the exit status and elapsed time.
sub job_script {
  my ($cmd, $log) = @_;
  my $qc = shell_quote($cmd);
  my $ql = shell_quote($log);
  return <<"END";
set -o pipefail
log=$ql
{ printf '# %s\\n' $qc; echo "# Started at \$(date) on \$(hostname)"; } > "\$log" || exit 1
start=\$(date +%s.%N)
( $cmd ) >> "\$log" 2>&1
rc=\$?
end=\$(date +%s.%N)
awk -v rc="\$rc" -v d="\$(date)" -v s="\$start" -v e="\$end" \\
  'BEGIN { printf "# Ended (code %d) at %s, elapsed time %.2f seconds\\n", rc, d, e - s }' >> "\$log"
exit \$rc
END
}

# Reads the exit status from a finished log ("" if the job never ended).
sub log_status {
  my ($log) = @_;
  open(my $fh, '<', $log) or return '';
  my $st = '';
  while (my $line = <$fh>) { $st = $1 if $line =~ m/^# Ended \(code (\d+)\)/; }
  return $st;
}

# Prints the summary and returns the exit code for the whole run.
sub report {
  my ($prog, $failed, $total) = @_;
  return 0 unless @$failed;
  print STDERR "$prog: " . scalar(@$failed) . " / $total failed, see:\n";
  print STDERR "  $_\n" for @$failed;
  return 1;
}

1;
