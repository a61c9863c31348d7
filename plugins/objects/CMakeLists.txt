# Object plugins (kind "object", cgda/world_object.h): the reference types a
# world file's [[objects]] are made of, one library each. The simbody
# simulator loads them by their `type`; it knows only the interface.
foreach(_object paintable_surface compliant_surface rigid_box contact_sphere)
  cgda_add_plugin(${_object} object ${_object}.cc)
  target_link_libraries(cgda_plugin_${_object} PRIVATE fmt::fmt cgda_config_vectors)
endforeach()
