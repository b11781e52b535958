# Benchmark programs print JSON and are never part of ctest: scripts/bench.sh runs them.
foreach(benchmark graph_build field polar map texture scaling corpus corpus_fields)
  add_executable(${benchmark} ${benchmark}.cpp)
  target_link_libraries(${benchmark} PRIVATE dirfield_programs)
endforeach()
