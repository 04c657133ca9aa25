# Sourced by `make test-asan` and scripts/fuzz.sh: the runtime options of the sanitizer build.
# - halt_on_error / abort_on_error: the first report ends the process with a failure status, so a
#   ctest case (or a CLI test checking the binary's exit code) fails instead of carrying on.
# - detect_leaks=1: formbench owns all its memory through RAII; a leak is a bug (LeakSanitizer
#   runs at exit of each instrumented process; uninstrumented children such as python3 and cbc
#   are not affected, they never load the ASan runtime: nothing is LD_PRELOADed).
# - strict_string_checks, detect_stack_use_after_return: cheap extra checks.
# - print_stacktrace for UBSan, so a report names the call chain.
export ASAN_OPTIONS="halt_on_error=1:abort_on_error=1:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
