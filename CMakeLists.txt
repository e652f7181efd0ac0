cmake_minimum_required(VERSION 3.18)
project(heed VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# A compiler cache, when the machine has one, makes rebuilds of several
# checkouts cheap; the build does not need it.
find_program(HEED_CCACHE ccache)
if(HEED_CCACHE)
  set(CMAKE_C_COMPILER_LAUNCHER ${HEED_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${HEED_CCACHE})
endif()

# HEED_SANITIZE: OFF, ON (= address,undefined), or a comma list of sanitizers
# for -fsanitize= (address,undefined | thread | undefined). scripts/sanitize.sh
# configures build-asan / build-tsan with it; docs/fuzzing.md has the results.
set(HEED_SANITIZE OFF CACHE STRING
  "Sanitizers: OFF, ON (address,undefined), address,undefined, thread")
# HEED_FUZZ: build the libFuzzer targets in tests/fuzz (clang only); every
# library is then instrumented for coverage with ASan+UBSan. scripts/fuzz.sh
# configures build-fuzz with it.
option(HEED_FUZZ "Build the libFuzzer targets in tests/fuzz (clang only)" OFF)
option(HEED_BUILD_TESTS "Build the GoogleTest suite" ON)
# HEED_WERROR: warnings are errors. Off for a build by hand (a newer
# compiler's new warning should not stop it); scripts/test.sh, CI's build,
# turns it on so the tree stays warning-free.
option(HEED_WERROR "Treat compiler warnings as errors (scripts/test.sh turns it on)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
if(HEED_WERROR)
  add_compile_options(-Werror)
endif()
if(HEED_SANITIZE)
  if(HEED_SANITIZE STREQUAL "ON" OR HEED_SANITIZE STREQUAL "1" OR HEED_SANITIZE STREQUAL "TRUE")
    set(HEED_SANITIZERS address,undefined)
  else()
    string(TOLOWER "${HEED_SANITIZE}" HEED_SANITIZERS)
  endif()
  if(HEED_SANITIZERS MATCHES "thread" AND HEED_SANITIZERS MATCHES "address")
    message(FATAL_ERROR "HEED_SANITIZE=${HEED_SANITIZE}: ThreadSanitizer cannot be combined with AddressSanitizer")
  endif()
  message(STATUS "Sanitizers: ${HEED_SANITIZERS}")
  # Frame pointers give the sanitizers' reports whole stacks; UBSan stops at
  # the first finding so a test fails instead of printing and passing.
  add_compile_options(-fsanitize=${HEED_SANITIZERS} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${HEED_SANITIZERS})
  if(HEED_SANITIZERS MATCHES "undefined")
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
endif()
if(HEED_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "HEED_FUZZ=ON needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
  endif()
  if(HEED_SANITIZE)
    message(FATAL_ERROR "HEED_FUZZ=ON brings its own sanitizers (address,undefined); leave HEED_SANITIZE off")
  endif()
  # fuzzer-no-link: coverage instrumentation in every library; only the fuzz
  # targets link libFuzzer's main (tests/fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined
                      -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d video videoio)
find_package(apriltag REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(Threads REQUIRED)
find_package(Qt5 5.12 REQUIRED COMPONENTS Core Gui Widgets Charts Test)

# Where the shipped scenarios and shaders live at run time; the build tree
# uses the source copy so `build/app/heed` works without an install step.
set(HEED_RESOURCE_DIR "${CMAKE_SOURCE_DIR}/resources")

# Includes are rooted at the repository ("engine/perception/desk_layout.h"),
# but no target sees the whole tree: each module's folder is reachable only
# through an include root of its own, build/include/<folder>/<folder> (a link
# to the source folder), which the module's library hands on with its other
# usage requirements. A file can therefore include a module's headers only
# where its target links that module (PUBLIC, or PRIVATE for the target's own
# sources), and "the recogniser never sees engine/sim" (architecture.md,
# "Dependencies point one way") is the build's to say: such an include does
# not compile. The link_closure test (tests/cmake) checks the links.
function(heed_module_headers target folder)
  string(REPLACE "/" "_" name "${folder}")
  set(root "${CMAKE_BINARY_DIR}/include/${name}")
  if(NOT EXISTS "${root}/${folder}")
    get_filename_component(parent "${root}/${folder}" DIRECTORY)
    file(MAKE_DIRECTORY "${parent}")
    file(CREATE_LINK "${CMAKE_SOURCE_DIR}/${folder}" "${root}/${folder}" SYMBOLIC)
  endif()
  target_include_directories(${target} PUBLIC "${root}")
  set_property(TARGET ${target} PROPERTY HEED_FOLDER "${folder}")
endfunction()

# The whole tree as include root, for what may look at anything: the tests,
# benchmarks and fuzzers.
add_library(heed_whole_tree INTERFACE)
target_include_directories(heed_whole_tree INTERFACE ${CMAKE_SOURCE_DIR})

add_subdirectory(engine)
add_subdirectory(ui)
add_subdirectory(app)

if(HEED_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(HEED_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# The link graph of every module, for the link_closure test (tests/cmake).
include(cmake/link_closure.cmake)
heed_write_link_graph("${CMAKE_BINARY_DIR}/link_graph.cmake")
