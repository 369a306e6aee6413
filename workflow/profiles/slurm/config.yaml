# Run the study on a SLURM cluster through Snakemake's executor plugin:
#   pip install snakemake-executor-plugin-slurm==2.8.0
#   snakemake --workflow-profile workflow/profiles/slurm [--configfile config/sweep.yaml]
# Jobs write only their declared outputs and logs, so they run on any node
# that sees the working directory (a shared filesystem).
#
# Point it at your cluster:
#   partition and account: uncomment them in default-resources below (a
#       --default-resources on the command line replaces that whole list, so
#       there it must repeat mem_mb, runtime and cpus_per_task). Without a
#       partition the cluster's default one is used; without an account the
#       plugin guesses it from sacctmgr/sshare; --slurm-no-account submits
#       without one;
#   --set-resources sweep_batch:runtime=60 sweep_batch:mem_mb=4000
#       sweep_batch:slurm_partition=long   changes one rule's request (runtime
#       in minutes, mem_mb in MB), keeping the others below;
#   --slurm-status-command squeue   on a cluster without an accounting
#       database (sacct reports nothing there; keep MinJobAge >= a few minutes);
#   --jobs N   the most jobs queued at once.
# .ci/cluster runs the .test/ study with this profile on a one-node cluster.
executor: slurm
jobs: 100
latency-wait: 60
retries: 1
# A job that fails on the cluster shows its log here.
show-failed-logs: true
default-resources:
  mem_mb: 2000
  runtime: 15          # minutes
  cpus_per_task: 1
  # slurm_partition: <partition>
  # slurm_account: <account>
# Per-rule requests (the rules' own `threads`/`resources` are the defaults:
# the rules that simulate compute their mem_mb from the config, ehsa.sampling's
# estimate; these are the measured needs on one core with headroom).
rerun-incomplete: true
set-resources:
  doe:
    runtime: 30
  simulate:
    runtime: 20
  timeseries:
    runtime: 10
  sweep_batch:
    runtime: 30
  sweep_spectral:
    mem_mb: 2000
    runtime: 20
  sweep_aggregate:
    mem_mb: 4000
    runtime: 10
  notebook:
    mem_mb: 3000
    runtime: 20
  book:
    mem_mb: 2000
    runtime: 15

# Small jobs go to SLURM together: every job costs a trip through the queue
# and a Snakemake start-up on its node (the plugin's job script), more than
# most of these rules' own work. The plugin (2.8.0) runs the rules of a group
# job one after another (each as its own `srun` step), so a group job needs
# one CPU (`cores: 1`, which also caps every rule at one thread: all of the
# study's rules use one) and a few group jobs side by side keep a node's CPUs
# busy:
#   inputs:    the study's roots (parameters, cycles, roads, DOE, sizing,
#              trade-off, rule graph) and the book's analyses (model check,
#              readings), 4 of them per job;
#   simulate:  the case study's simulations with their aggregation (one job
#              per cycle, road class and wheel input), and the example's
#              body motion per design;
#   notebooks: the book's notebooks, 4 per job (the book is one job of its own);
#   families:  the families chapter's tables (they follow the simulations);
#   loads:     the real loads' runs, 3 per job (they need only the sizing, so
#              they run beside the simulations).
# The sweep's batches stay one job each: they are the work worth spreading
# over nodes. --groups/--group-components on the command line replace these.
cores: 1
groups:
  parameters: inputs
  parameters_design: inputs
  parameters_designs: inputs
  cycles: inputs
  road_summary: inputs
  road_example: inputs
  road_psd: inputs
  doe: inputs
  sizing: inputs
  tradeoff_curve: inputs
  tradeoff: inputs
  rulegraph: inputs
  model_check: inputs
  readings: inputs
  simulate: simulate
  timeseries: simulate
  aggregate: simulate
  notebook: notebooks
  families_properties: families
  families_aggregate: families
  families_tradeoff: families
  loads_survival: loads
  loads_variants: loads
group-components:
  inputs: 4
  simulate: 1
  notebooks: 4
  families: 10
  loads: 3
