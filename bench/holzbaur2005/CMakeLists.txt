add_executable(bench_holzbaur2005 bench_holzbaur2005.cpp)
target_link_libraries(bench_holzbaur2005 PRIVATE fesarm::holzbaur2005 fesarm::engine)
