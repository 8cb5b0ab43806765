# Peer benchmarks: the same chains in other rigid-body libraries and in exodyn, side by side
# in one binary, so that ratios come from one run on one machine (bench/README.md).
# Optional: configured only when the peer is found; CI does not need it.

# Pinocchio. Only its header target is linked, without PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION:
# every Pinocchio algorithm is then instantiated in this translation unit with the same
# compiler and flags (-O3, -march=native) as exodyn's, rather than taken precompiled from
# libpinocchio_default (built for a generic x86-64, and with another Eigen alignment under
# AVX-512, which would also be an ABI hazard).
exodyn_add_benchmark(exodyn_bench_peers SOURCES bench_pinocchio.cpp LIBS pinocchio::pinocchio_headers)
message(STATUS "exodyn bench: peer benchmark against Pinocchio ${pinocchio_VERSION} (${pinocchio_DIR})")
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # g++ 12 + Eigen 3.4 masked AVX-512 loads of 6-vectors: false -Warray-bounds/-Wstringop-overread
  # inside Pinocchio's spatial algebra.
  target_compile_options(exodyn_bench_peers PRIVATE -Wno-array-bounds -Wno-stringop-overread)
endif()
