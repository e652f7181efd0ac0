# Widget tests (issue 10): tests/ui/<file>_test.cc mirror ui/<file>.cc.
