# The layering rule of the source tree (README "How it is built"), run as the ctest test "layers":
#   renderer/ (base/, materials/, textures/)  includes only renderer/
#   camera/, integrators/, post/              include only renderer/ and their own folder
#   study/ (experiments over the whole core)  includes renderer/, camera/, post/ and itself
#   nothing but cli/ and bench/ includes cli/ or bench/
#   python/ (the module, a thin layer like cli/) includes the core only: renderer/, camera/,
#   integrators/, post/, study/
# A file that breaks it is named with the offending line, and the test fails.
set(_errors "")
function(check_folder folder allowed)
  set(_found "")
  file(GLOB_RECURSE _files ${ROOT}/${folder}/*.h ${ROOT}/${folder}/*.cpp)
  foreach(_f ${_files})
    file(STRINGS ${_f} _lines REGEX "^[ \t]*#[ \t]*include[ \t]*\"")
    foreach(_l ${_lines})
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*\"([^\"]*)\".*" "\\1" _inc "${_l}")
      string(REGEX MATCH "^[a-z_]+/" _top "${_inc}")
      if(_top STREQUAL "")
        continue()
      endif()
      string(REGEX REPLACE "/$" "" _top "${_top}")
      list(FIND allowed ${_top} _ok)
      if(_ok EQUAL -1)
        file(RELATIVE_PATH _rel ${ROOT} ${_f})
        string(APPEND _found "${_rel}: includes \"${_inc}\" (${folder}/ may include only: ${allowed})\n")
      endif()
    endforeach()
  endforeach()
  set(_errors "${_errors}${_found}" PARENT_SCOPE)
endfunction()
check_folder(renderer "renderer")
check_folder(camera "renderer;camera")
check_folder(integrators "renderer;integrators")
check_folder(post "renderer;post")
check_folder(study "renderer;camera;post;study")
check_folder(python "renderer;camera;integrators;post;study")
if(NOT _errors STREQUAL "")
  message(FATAL_ERROR "layering broken:\n${_errors}")
endif()
message(STATUS "layers: every include runs downwards")
