# Snakemake 7 profile for Slurm: every DEM point is one sbatch job of one core, with the
# runtime and memory the Snakefile estimates for it (paper-figures/rates.yaml: measured
# particle-steps/s x the point's steps, x runtime_safety + runtime_pad_min). Reports and
# figures are local rules: they run on the submitting node.
#   paper-figures/make all --preset paper --slurm           (or: snakemake --profile paper-figures/profiles/slurm ...)
# Site settings (partition, account, QOS) go in SBATCH_* environment variables, e.g.
#   export SBATCH_PARTITION=compute SBATCH_ACCOUNT=myproject
# A point longer than the site's time limit is cut off by Slurm; with gouge's checkpoints
# (gouge shear resumes when the same command is run again) resubmitting continues it:
# run the same make command again (paper-figures/README.md, "Slurm").
cluster: "mkdir -p slurm-logs && sbatch --parsable --job-name=gouge-{rule}-{wildcards} --cpus-per-task={threads} --ntasks=1 --time={resources.runtime} --mem={resources.mem_mb} --output=slurm-logs/%x-%j.out"
jobs: 200
latency-wait: 60
max-jobs-per-second: 5
restart-times: 0
keep-going: true
rerun-triggers: mtime
