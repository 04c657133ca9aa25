# Tests of formbench::milp are added here.
