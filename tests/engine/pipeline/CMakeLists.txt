# Tests of engine/pipeline.
