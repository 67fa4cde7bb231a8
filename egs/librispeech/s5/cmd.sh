# egs/synth/s5/cmd.sh: how heavy steps run. utils/run.pl runs them on this
# shellcheck shell=bash
# machine; on a Slurm cluster use utils/slurm.pl (same arguments) and put the
# partition and account in conf/slurm.conf.
export train_cmd="utils/run.pl"
export decode_cmd="utils/run.pl"
