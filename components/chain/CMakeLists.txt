# Serial chains from a URDF: the one component family that links outside Eigen and std. urdfdom
# (with TinyXML for element lines and console_bridge for its messages) parses the URDF, Orocos KDL
# runs the recursive algorithms; both stay behind the .cpp files (chain_model_impl.hpp), so the
# public headers show Eigen and std only. All Debian packages (tools/setup.sh).
find_package(orocos_kdl 1.4 REQUIRED)
find_path(SERVOFLOW_URDFDOM_INCLUDE urdf_parser/urdf_parser.h)
foreach(lib urdfdom_model console_bridge tinyxml)
  find_library(SERVOFLOW_LIB_${lib} ${lib})
  if(NOT SERVOFLOW_LIB_${lib} OR NOT SERVOFLOW_URDFDOM_INCLUDE)
    message(FATAL_ERROR "components/chain needs lib${lib} and the urdfdom headers: install liburdfdom-dev (tools/setup.sh)")
  endif()
endforeach()
servoflow_component_family(DEPS servoflow::motor servoflow::kinematics)
target_include_directories(servoflow_chain SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS} ${SERVOFLOW_URDFDOM_INCLUDE})
target_link_libraries(servoflow_chain PRIVATE ${orocos_kdl_LIBRARIES} ${SERVOFLOW_LIB_urdfdom_model}
                      ${SERVOFLOW_LIB_console_bridge} ${SERVOFLOW_LIB_tinyxml})
