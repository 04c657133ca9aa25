# Tests of formbench::policy are added here.
