# Tests of formbench::bench are added here.
