# libFuzzer target of the board protocol (SERVOFLOW_FUZZ=ON). It is compiled with clang++ (Debian:
# clang + libclang-rt-14-dev) by a custom command, whatever compiler builds the rest, from the
# pure-std sources of components/board, with AddressSanitizer and UBSan. The ctest runs a bounded,
# deterministic campaign (-seed=1, fixed number of runs, no corpus written anywhere).
find_program(SERVOFLOW_CLANGXX NAMES clang++ clang++-14 REQUIRED)
set(board ${PROJECT_SOURCE_DIR}/components/board)
set(fuzz_sources ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_board.cpp ${board}/crc16.cpp ${board}/protocol.cpp
                 ${board}/frame_parser.cpp ${board}/board_firmware.cpp)
set(fuzz_bin ${CMAKE_BINARY_DIR}/bin/fuzz_board)
add_custom_command(
  OUTPUT ${fuzz_bin}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/bin
  COMMAND ${SERVOFLOW_CLANGXX} -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
          -Wall -Wextra -I${PROJECT_SOURCE_DIR}/components ${fuzz_sources} -o ${fuzz_bin}
  DEPENDS ${fuzz_sources} ${board}/crc16.hpp ${board}/protocol.hpp ${board}/frame_parser.hpp ${board}/board_firmware.hpp
  COMMENT "clang++ -fsanitize=fuzzer fuzz_board"
  VERBATIM)
add_custom_target(fuzz_board ALL DEPENDS ${fuzz_bin})
set(SERVOFLOW_FUZZ_RUNS 200000 CACHE STRING "libFuzzer -runs for the fuzz_board ctest")
add_test(NAME fuzz_board COMMAND ${fuzz_bin} -seed=1 -runs=${SERVOFLOW_FUZZ_RUNS} -max_total_time=30 -max_len=4096
         -print_final_stats=1)
set_tests_properties(fuzz_board PROPERTIES LABELS fuzz TIMEOUT 120)

# libFuzzer target of the graph loader (tests/fuzz/fuzz_graph_loader.cpp): the loader's sources
# and yaml-cpp, seeded with every graph of graphs/ and tests/runtime/graphs/. libFuzzer writes new
# inputs into its first corpus folder, so the ctest gives it a fresh copy in the build tree.
set(loader_sources ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_graph_loader.cpp ${PROJECT_SOURCE_DIR}/runtime/src/graph_loader.cpp
                   ${PROJECT_SOURCE_DIR}/runtime/src/diagnostics.cpp ${PROJECT_SOURCE_DIR}/runtime/src/yaml_file.cpp)
set(loader_headers ${PROJECT_SOURCE_DIR}/runtime/src/graph_spec.hpp ${PROJECT_SOURCE_DIR}/runtime/src/diagnostics.hpp
                   ${PROJECT_SOURCE_DIR}/runtime/src/yaml_file.hpp)
set(loader_bin ${CMAKE_BINARY_DIR}/bin/fuzz_graph_loader)
add_custom_command(
  OUTPUT ${loader_bin}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/bin
  COMMAND ${SERVOFLOW_CLANGXX} -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
          -Wall -Wextra -I${PROJECT_SOURCE_DIR}/runtime/src -I${PROJECT_SOURCE_DIR}/runtime/include
          -DSERVOFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ${loader_sources} -lyaml-cpp -o ${loader_bin}
  DEPENDS ${loader_sources} ${loader_headers}
  COMMENT "clang++ -fsanitize=fuzzer fuzz_graph_loader"
  VERBATIM)
add_custom_target(fuzz_graph_loader ALL DEPENDS ${loader_bin})
file(GLOB loader_seeds ${PROJECT_SOURCE_DIR}/graphs/*/*.yaml ${PROJECT_SOURCE_DIR}/tests/runtime/graphs/*.yaml
     ${PROJECT_SOURCE_DIR}/tests/runtime/graphs/bad/*.yaml)
set(loader_corpus ${CMAKE_BINARY_DIR}/fuzz_graph_loader_corpus)
set(SERVOFLOW_LOADER_FUZZ_RUNS 20000 CACHE STRING "libFuzzer -runs for the fuzz_graph_loader ctest")
add_test(NAME fuzz_graph_loader
         COMMAND sh -c "rm -rf \"$CORPUS\" && mkdir -p \"$CORPUS\" && i=0 && for f; do i=$((i+1)); cp \"$f\" \"$CORPUS/$i.yaml\"; done && exec \"$BIN\" -seed=1 -runs=$RUNS -max_total_time=60 -max_len=65536 -timeout=10 -print_final_stats=1 \"$CORPUS\""
                 fuzz ${loader_seeds})
set_tests_properties(fuzz_graph_loader PROPERTIES LABELS fuzz TIMEOUT 180
                     ENVIRONMENT "CORPUS=${loader_corpus};BIN=${loader_bin};RUNS=${SERVOFLOW_LOADER_FUZZ_RUNS}")
