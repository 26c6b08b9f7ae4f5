# `layerlens bids` as a Snakemake workflow (docs/bids.md). Override on the command line:
#   snakemake -s workflow/Snakefile --cores 2 --config bids=DIR out=DIR
bids: ""                 # the BIDS dataset (with dataset_description.json)
out: ""                  # output folder; the derivatives go to OUT/layerlens
layerlens: "layerlens"   # the command (a path, or a name on PATH on every node)
participant_label: []    # subjects to process (empty: every subject outside .bidsignore)
session_label: []        # sessions to process (empty: all)
frac: 0.5                # brain extraction's fractional threshold
threads: 2               # per participant job: the pipeline's worker threads
mem_mb: 6000             # per participant job: about 400 bytes a voxel (2.9 GB peak measured on a 1 mm head)
runtime_min: 30          # per participant job (about 15 s a subject on 2 cores here)
