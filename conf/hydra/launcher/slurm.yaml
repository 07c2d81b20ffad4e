# @package hydra.launcher
# SLURM sweeps through hydra-submitit-launcher: one sbatch array task per job of the sweep.
#   python train.py -m pipeline=curriculum seed=1,2,3 hydra/launcher=slurm hydra.launcher.partition=<partition>
# Run folders stay where hydra.sweep.dir puts them (conf/train.yaml); submitit's own logs and pickles go to
# <sweep dir>/.submitit/<job id>. Every value below can be overridden as hydra.launcher.<key>=...
defaults:
  - submitit_slurm
  - _self_

# the cluster partition (`sinfo -s` lists them); null = the cluster's default partition
partition: null
# wall-clock limit per job; a job past it is killed (resume it with `python train.py resume=<run dir>`)
timeout_min: 1440
# the learner uses one torch thread (threads=auto) and the simulator another
cpus_per_task: 2
# training runs on the CPU
gpus_per_node: 0
mem_gb: 8
tasks_per_node: 1
nodes: 1
# at most this many jobs of the array run at once
array_parallelism: 64
# no automatic re-submission on timeout: a re-submitted job would start again from frame 0 (resume= is not
# set for it), so a timed-out run is continued by hand with resume=<run dir>
max_num_timeout: 0
# e.g. [module load python/3.11, source ~/venvs/nrnh/bin/activate]
setup: null
# extra sbatch options, e.g. {account: myproject, mail-type: END}
additional_parameters: {}
