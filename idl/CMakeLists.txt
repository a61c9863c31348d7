# The DDS types: one .idl per concern, C++ generated at build time by
# fastddsgen into the build tree (never committed) and built as cgda_idl.
# Generated code is not ours: no cgda_warnings, and its headers are SYSTEM.
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_program(CGDA_FASTDDSGEN fastddsgen REQUIRED)

set(CGDA_IDL_NAMES
  stamp joint_state joint_command wrench image feature_vector
  execution_progress run_summary action_model emergency_stop world_state move_target
  # ROS 2 standard messages (type names <package>::msg::dds_::<Type>_)
  ros2_builtin_interfaces ros2_std_msgs ros2_geometry_msgs ros2_sensor_msgs
  ros2_trajectory_msgs)

set(_gen_root ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(_gen_dir ${_gen_root}/cgda/msg)
set(_tmp_dir ${CMAKE_CURRENT_BINARY_DIR}/fastddsgen-tmp)
set(_idls)
set(_outputs)
set(_sources)
foreach(_name IN LISTS CGDA_IDL_NAMES)
  list(APPEND _idls ${CMAKE_CURRENT_SOURCE_DIR}/${_name}.idl)
  list(APPEND _outputs ${_gen_dir}/${_name}.h ${_gen_dir}/${_name}PubSubTypes.h)
  list(APPEND _sources ${_gen_dir}/${_name}.cxx ${_gen_dir}/${_name}PubSubTypes.cxx)
endforeach()

# One JVM for all files (fastddsgen takes ~1 s to start). Plain IDL 4, no
# -typeobject: Fast CDR 1.x speaks XCDR1, which every DDS vendor reads.
add_custom_command(
  OUTPUT ${_outputs} ${_sources}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_gen_dir} ${_tmp_dir}
  COMMAND ${CGDA_FASTDDSGEN} -replace -d ${_gen_dir} -t ${_tmp_dir} -I ${CMAKE_CURRENT_SOURCE_DIR} ${_idls}
  DEPENDS ${_idls}
  COMMENT "fastddsgen: generating the cgda::msg DDS types"
  VERBATIM)

add_library(cgda_idl SHARED ${_sources} ${_outputs})
add_library(cgda::idl ALIAS cgda_idl)
target_include_directories(cgda_idl SYSTEM PUBLIC $<BUILD_INTERFACE:${_gen_root}>)
target_link_libraries(cgda_idl PUBLIC fastcdr fastrtps)
set_target_properties(cgda_idl PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
install(TARGETS cgda_idl LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${_gen_dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/cgda/msg FILES_MATCHING PATTERN "*.h")
