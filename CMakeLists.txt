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

option(HEED_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HEED_BUILD_TESTS "Build the GoogleTest suite" ON)

add_compile_options(-Wall -Wextra -Wpedantic)
if(HEED_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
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

include_directories(${CMAKE_SOURCE_DIR})

add_subdirectory(engine)
add_subdirectory(ui)
add_subdirectory(app)

if(HEED_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
