# heed_eval: see the module's sources.
