# heed_hammer: see the module's sources.
