# Benchmarks (Google Benchmark). Built in Release by `make bench`; never run as timed tests.
