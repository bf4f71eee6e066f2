# Sanitizer and fuzzing builds.
#
#   -DXHMAP_SANITIZE=address,undefined   any list -fsanitize= takes; every
#       target of the project (generated code included) is compiled and
#       linked with it, with frame pointers, and no sanitizer recovers, so a
#       UBSan finding fails the test that hit it. The one exception, the
#       synthetic scene renderer, is explained in xhmap_sanitizers_finish().
#   -DXHMAP_FUZZ=ON   the libFuzzer targets of tests/fuzz (clang only). All
#       project code then carries libFuzzer's coverage instrumentation, and
#       XHMAP_SANITIZE defaults to address,undefined.
#
# Include before the first add_subdirectory(); call xhmap_sanitizers_finish()
# after the last one.

set(XHMAP_SANITIZE "" CACHE STRING
    "Sanitizers for every target, as a -fsanitize= list (e.g. address,undefined)")
option(XHMAP_FUZZ "Build the libFuzzer targets in tests/fuzz (needs clang)" OFF)

if(XHMAP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang" OR NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR
      "XHMAP_FUZZ needs clang for libFuzzer, got ${CMAKE_CXX_COMPILER_ID}: configure a fresh "
      "build folder with -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  if(NOT XHMAP_SANITIZE)
    set(XHMAP_SANITIZE "address,undefined")
  endif()
endif()

if(XHMAP_SANITIZE)
  if(XHMAP_SANITIZE MATCHES "[ ;]")
    message(FATAL_ERROR "XHMAP_SANITIZE is a comma list without spaces, got '${XHMAP_SANITIZE}'")
  endif()
  message(STATUS "xhmap: -fsanitize=${XHMAP_SANITIZE}")
  add_compile_options(-fsanitize=${XHMAP_SANITIZE} -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${XHMAP_SANITIZE})
  if(XHMAP_FUZZ)
    add_compile_options(-fsanitize=fuzzer-no-link)
  endif()

  # Run-time defaults compiled into every executable (the environment's
  # ASAN_OPTIONS, LSAN_OPTIONS and UBSAN_OPTIONS still override them), so
  # ctest, the services the tests start and a hand-run program all use the
  # leak suppressions in tests/sanitizers/lsan.supp.
  add_library(xhmap_sanitizer_defaults OBJECT
              ${PROJECT_SOURCE_DIR}/tests/sanitizers/sanitizer_defaults.cpp)
  # Reports name files and lines only through llvm-symbolizer, which the
  # runtimes look for under that name alone; Debian installs it versioned.
  get_filename_component(clang_dir ${CMAKE_CXX_COMPILER} DIRECTORY)
  find_program(XHMAP_LLVM_SYMBOLIZER NAMES llvm-symbolizer llvm-symbolizer-14
               HINTS ${clang_dir} /usr/lib/llvm-14/bin)
  if(NOT XHMAP_LLVM_SYMBOLIZER)
    set(XHMAP_LLVM_SYMBOLIZER "")
  endif()
  target_compile_definitions(xhmap_sanitizer_defaults PRIVATE
    XHMAP_LSAN_SUPPRESSIONS="${PROJECT_SOURCE_DIR}/tests/sanitizers/lsan.supp"
    XHMAP_LLVM_SYMBOLIZER="${XHMAP_LLVM_SYMBOLIZER}")
  set_target_properties(xhmap_sanitizer_defaults PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()

# Every build-system target below 'dir', recursively.
function(_xhmap_collect_targets dir out)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(sub ${subdirs})
    _xhmap_collect_targets(${sub} sub_targets)
    list(APPEND targets ${sub_targets})
  endforeach()
  set(${out} ${targets} PARENT_SCOPE)
endfunction()

# Links the run-time defaults into every executable. With clang, shared
# objects do not carry the sanitizer runtime (the executable that loads them
# does), so their -Wl,--no-undefined is lifted for the __asan_* / __ubsan_*
# symbols. Sanitizers that own the allocator get the allocation counter of
# the zero-allocation tests built on their hooks.
function(xhmap_sanitizers_finish)
  if(NOT XHMAP_SANITIZE)
    return()
  endif()
  if(TARGET xhmap_allocation_counter AND XHMAP_SANITIZE MATCHES "(^|,)(address|thread|memory)(,|$)")
    set_property(TARGET xhmap_allocation_counter PROPERTY SOURCES
                 ${PROJECT_SOURCE_DIR}/services/common/testing/allocation_tally.cpp
                 ${PROJECT_SOURCE_DIR}/tests/sanitizers/allocation_counter_hooks.cpp)
  endif()
  # The synthetic scene renderer reads no outside input (its scene passed
  # the option checks) and spends the camera's frame time in small Eigen
  # expressions, which UBSan's checks and the fuzzing coverage make about
  # six times slower: the camera then publishes under 2 Hz instead of 10
  # and the service tests' tracks miss frames. It keeps ASan only.
  if(TARGET xhmap_scene)
    target_compile_options(xhmap_scene PRIVATE -fno-sanitize=undefined
                           $<$<BOOL:${XHMAP_FUZZ}>:-fno-sanitize=fuzzer-no-link>)
  endif()
  _xhmap_collect_targets(${PROJECT_SOURCE_DIR} targets)
  foreach(target ${targets})
    get_target_property(type ${target} TYPE)
    if(type STREQUAL "EXECUTABLE")
      target_link_libraries(${target} PRIVATE xhmap_sanitizer_defaults)
    elseif(type MATCHES "^(SHARED|MODULE)_LIBRARY$" AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
      target_link_options(${target} PRIVATE -Wl,-z,undefs)
    endif()
  endforeach()
endfunction()
