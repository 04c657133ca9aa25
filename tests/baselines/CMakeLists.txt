# Tests of formbench::baselines are added here.
