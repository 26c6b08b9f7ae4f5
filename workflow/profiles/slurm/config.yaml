# Snakemake 7 profile: every participant job through Slurm (Snakemake's own --slurm executor:
# sbatch per job, status from sacct, or scontrol where accounting is off). The group job and
# the subject listing run where snakemake runs. For a real cluster see docs/bids.md: add
# slurm_account / slurm_partition below, and lower max-status-checks-per-second.
slurm: true
jobs: 100                       # jobs queued or running at once
keep-going: true                # a failed subject does not stop the others
rerun-incomplete: true          # a job killed half-way is run again (it writes only what is missing)
latency-wait: 60                # shared file systems may show a job's outputs late
max-status-checks-per-second: 1 # one sweep over the running jobs a second (Snakemake's Slurm default: 1 per 30 s)
printshellcmds: true
# The participant rule declares threads, mem_mb and runtime itself (workflow/config.yaml). For a
# cluster that needs an account or a partition other than its default:
# default-resources:
#   - slurm_account=myaccount
#   - slurm_partition=mypartition
