# Tests of formbench::lib are added here.
