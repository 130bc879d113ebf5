# Unit tests of components/: one folder per component family, each with its own CMakeLists.txt
# calling servoflow_add_unit_test(test_<family> SOURCES ... DEPS servoflow::<family>).
file(GLOB families LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT families)
foreach(family IN LISTS families)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${family}/CMakeLists.txt)
    add_subdirectory(${family})
  endif()
endforeach()
