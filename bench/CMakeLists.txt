# Google Benchmark micro-benchmarks of the hot stages (tessera bench covers
# whole scenes).
