# Configuration of the reproduction pipeline (Snakefile), validated against
# inputs/schemas/pipeline.schema.json.
# scenes: "all" runs every inputs/scenes/*.yaml; or list scene names (file stems) to run.
scenes: all
