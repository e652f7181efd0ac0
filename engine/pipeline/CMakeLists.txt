# heed_pipeline: see the module's sources.
