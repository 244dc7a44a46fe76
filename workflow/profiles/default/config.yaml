# Local runs (picked up automatically by Snakemake >= 8 from workflow/profiles/default).
cores: 2
printshellcmds: true
rerun-incomplete: true
keep-going: false
