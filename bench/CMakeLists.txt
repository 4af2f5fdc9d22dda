# bench/: Google Benchmark programs (off by default: -DASMC_BUILD_BENCH=ON or preset "bench").
file(GLOB ASMC_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${ASMC_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  asmc_add_bench(${name} SOURCES ${src} DEPENDS asmc::sim asmc::lyapunov asmc::singularity)
endforeach()
