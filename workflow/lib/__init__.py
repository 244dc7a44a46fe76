"""Python helpers of the Snakemake rules (``workflow/rules/*.smk``), kept out of the rules files
so that those hold rules only (``snakemake --lint``: "Mixed rules and functions").

Imported by the rules files as ``from workflow.lib.<module> import ...`` (the Snakefile's folder
is on ``sys.path`` while Snakemake parses it). Never ``import workflow.lib...``: that would bind
the name ``workflow``, which in a Snakefile is Snakemake's workflow object.
"""
