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
