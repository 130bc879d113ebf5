# Unit tests of components/: one folder per component family, each with its own CMakeLists.txt
# calling servoflow_family_tests() (all test_*.cpp there form test_<family>).
servoflow_add_subdirectories()
