# Google Benchmark kernels of the batched integrator (not run by ctest):
#   build/bin/swc_bench_kernels [--benchmark_filter=...]
add_executable(swc_bench_kernels kernels_bench.cc)
target_link_libraries(swc_bench_kernels PRIVATE swc::swc benchmark::benchmark)
target_compile_options(swc_bench_kernels PRIVATE ${SWC_WARNINGS})
