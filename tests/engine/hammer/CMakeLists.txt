# Tests of engine/hammer.
