# Tests of engine/perception.
