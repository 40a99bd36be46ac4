# Google Benchmark micro-benchmarks and the end-to-end suite; each stage adds its own.
