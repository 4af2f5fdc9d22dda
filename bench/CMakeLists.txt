# bench/: Google Benchmark programs (off by default: -DASMC_BUILD_BENCH=ON or preset "bench").
file(GLOB ASMC_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${ASMC_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  asmc_add_bench(${name} SOURCES ${src} DEPENDS asmc::sim asmc::lyapunov asmc::singularity)
endforeach()
if(TARGET check_bench)  # drives asmc check / asmc sweep through the app library
  target_link_libraries(check_bench PRIVATE asmc::app_support)
  target_compile_definitions(check_bench PRIVATE ASMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(check_bench PRIVATE ${PROJECT_SOURCE_DIR}/proofs_tests/include)
endif()
