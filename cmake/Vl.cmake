# Helpers that keep each layer's CMakeLists.txt to a few lines.

# vl_add_layers(<layer>...): add the listed sub-folders that exist, so a layer
# can be planned in the parent before its folder is written.
function(vl_add_layers)
  foreach(layer IN LISTS ARGN)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
      add_subdirectory(${layer})
    endif()
  endforeach()
endfunction()

# vl_library(<name> SOURCES ... [PUBLIC_LIBS ...] [PRIVATE_LIBS ...]
#            [PRIVATE_HEADERS ...])
# Include paths are rooted at the repository, so headers are included as
# "localizer/geometry/rigid3.h". Every header of the folder is public except
# PRIVATE_HEADERS (included only by .cc files, which then link what the
# header includes). PUBLIC_LIBS are exactly what the public headers include,
# PRIVATE_LIBS what only .cc files and private headers use: the
# LibraryDependencies test (cmake/VlCheckLibraryDeps.cmake) checks both.
function(vl_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_LIBS;PRIVATE_LIBS;PRIVATE_HEADERS"
                        ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_LIBS} PRIVATE ${ARG_PRIVATE_LIBS})
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON
                        VL_PRIVATE_HEADERS "${ARG_PRIVATE_HEADERS}")
  set_property(GLOBAL APPEND PROPERTY VL_LIBRARIES ${name})
  if(VL_CHECK_HEADERS)
    vl_check_headers(${name} "${ARG_PRIVATE_HEADERS}")
  endif()
endfunction()

# With VL_CHECK_HEADERS: <name>_headers compiles each public header of the
# library on its own against the library's PUBLIC usage requirements only,
# so a header that misses an include, or a dependency its library does not
# declare PUBLIC, fails to build.
function(vl_check_headers name private_headers)
  file(GLOB headers RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
  file(RELATIVE_PATH folder ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  set(sources)
  foreach(header IN LISTS headers)
    if(header IN_LIST private_headers)
      continue()
    endif()
    string(MAKE_C_IDENTIFIER ${header} id)
    set(source ${CMAKE_CURRENT_BINARY_DIR}/header_check/${id}.cc)
    file(CONFIGURE OUTPUT ${source} CONTENT "#include \"${folder}/${header}\"\n")
    list(APPEND sources ${source})
  endforeach()
  if(sources)
    add_library(${name}_headers OBJECT ${sources})
    # The library's interface: its include root and its PUBLIC deps' usage
    # requirements, not its PRIVATE ones.
    target_link_libraries(${name}_headers PRIVATE ${name})
  endif()
endfunction()

# Writes what LibraryDependencies checks: each vl library's folder, PUBLIC
# and PRIVATE link libraries and private headers. Called once, after every
# library is defined.
function(vl_write_library_manifest file)
  get_property(libraries GLOBAL PROPERTY VL_LIBRARIES)
  set(text "set(VL_LIBRARIES \"${libraries}\")\n")
  foreach(name IN LISTS libraries)
    get_target_property(dir ${name} SOURCE_DIR)
    file(RELATIVE_PATH folder ${PROJECT_SOURCE_DIR} ${dir})
    get_target_property(all ${name} LINK_LIBRARIES)
    get_target_property(interface ${name} INTERFACE_LINK_LIBRARIES)
    get_target_property(private_headers ${name} VL_PRIVATE_HEADERS)
    set(public)
    foreach(lib IN LISTS interface)
      if(NOT lib MATCHES "^\\$<LINK_ONLY:")
        list(APPEND public ${lib})
      endif()
    endforeach()
    set(private ${all})
    if(public)
      list(REMOVE_ITEM private ${public})
    endif()
    string(APPEND text "set(VL_${name}_FOLDER \"${folder}\")\n"
                       "set(VL_${name}_PUBLIC \"${public}\")\n"
                       "set(VL_${name}_PRIVATE \"${private}\")\n"
                       "set(VL_${name}_PRIVATE_HEADERS \"${private_headers}\")\n")
  endforeach()
  file(WRITE ${file} "${text}")
endfunction()

# vl_tool(<binary-name> SOURCES ... LIBS ...)
function(vl_tool name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  install(TARGETS ${name} RUNTIME DESTINATION bin)
endfunction()

# vl_test(<name> SOURCES ... LIBS ... [LABELS ...])
# One GoogleTest executable; its cases are registered with CTest one by one.
# LABELS slow marks tests the sanitizer job leaves out (others are `unit`).
function(vl_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} vl_test_paths GTest::gtest
                        GTest::gtest_main GTest::gmock)
  # One label per test: gtest_discover_tests writes PROPERTIES values
  # unquoted, so a list would be split into separate properties.
  set(labels unit)
  if(ARG_LABELS)
    list(GET ARG_LABELS 0 labels)
  endif()
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${PROJECT_BINARY_DIR}
    DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS "${labels}" TIMEOUT 600)
endfunction()

# vl_benchmark(<name> SOURCES ... LIBS ...)
function(vl_benchmark name)
  if(NOT VL_BUILD_BENCHMARKS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark benchmark::benchmark_main)
endfunction()
