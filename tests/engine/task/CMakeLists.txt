# Tests of engine/task.
