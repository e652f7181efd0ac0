# heed_io: see the module's sources.
