# Google Benchmark kernels are added per part.
