# heed_task: see the module's sources.
