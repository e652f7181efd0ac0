# Tests of engine/saliency.
