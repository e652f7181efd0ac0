# heed_perception: see the module's sources.
