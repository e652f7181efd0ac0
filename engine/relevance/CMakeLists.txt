# heed_relevance: see the module's sources.
