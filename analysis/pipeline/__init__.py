"""Steps that read and write files (what the CLI and the Snakefile call), access to a
finished results folder, and the code each step depends on."""
