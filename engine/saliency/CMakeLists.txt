# heed_saliency: see the module's sources.
