# Tests of engine/eval.
