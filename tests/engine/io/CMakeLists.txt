# Tests of engine/io.
