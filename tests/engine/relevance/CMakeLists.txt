# Tests of engine/relevance.
