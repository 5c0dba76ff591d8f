cmake_minimum_required(VERSION 3.16.3)
# ITK's CMake configuration needs the C language as well as C++.
project(DeformableBiomechanicalModels VERSION 0.1.0 LANGUAGES C CXX)

# The library requires C++14 of itself and its users (target_compile_features in src/). Standalone, the whole
# build is strict C++14 (-std=c++14, not GCC's default gnu++17), so a C++17 construct fails here as it would in
# ITK 5.2's tree, which compiles with CMAKE_CXX_STANDARD 11 plus the features a module requires.
if(NOT CMAKE_CXX_STANDARD)
  set(CMAKE_CXX_STANDARD 14)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
endif()

option(DBM_ENABLE_SANITIZERS "Build the module, tests and examples with AddressSanitizer and UBSan" OFF)
option(DBM_BUILD_BENCHMARKS "Build the Google Benchmark programs bench_<stage>" ON)
option(DBM_BUILD_EXAMPLES "Build the example programs" ON)
option(DBM_BUILD_FUZZERS "Build the libFuzzer targets for the model readers (Clang; scripts/run-fuzzers.sh)" OFF)
option(DBM_FORCE_STANDALONE "Build with plain CMake targets even if ITKModuleExternal.cmake is available" OFF)

# float-cast-overflow is not part of "undefined": a double outside an int's range cast to int is caught too.
if(DBM_ENABLE_SANITIZERS)
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()
if(DBM_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "DBM_BUILD_FUZZERS needs Clang's libFuzzer; configure with CXX=clang++ (compiler: ${CMAKE_CXX_COMPILER_ID})")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined,float-cast-overflow -fno-omit-frame-pointer
                      -fno-sanitize-recover=all
                      -include ${CMAKE_CURRENT_SOURCE_DIR}/test/fuzz/dbmClangITKCompilerDetection.h)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()

# VTK is not an ITK module: find it before either ITK path (it is used by src/ only, for file IO).
find_package(VTK 9 REQUIRED COMPONENTS IOXML IOLegacy CommonDataModel CommonCore)

# The module's headers live in include/itk so that users write #include "itkName.h" as for ITK.
set(DeformableBiomechanicalModels_INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/include/itk
                                               ${CMAKE_CURRENT_BINARY_DIR}/include)
set(DeformableBiomechanicalModels_LIBRARIES DeformableBiomechanicalModels)
set(DeformableBiomechanicalModels_SYSTEM_INCLUDE_DIRS "")
file(GLOB DBM_PUBLIC_HEADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/include/itk/*.h
     ${CMAKE_CURRENT_SOURCE_DIR}/include/itk/*.hxx)

# In ITK's modes the library links VTK (privately, but a static library carries it in its link interface):
# ITK's module file, read by every find_package(ITK), finds VTK for the consumer before it loads the targets.
set(DeformableBiomechanicalModels_EXPORT_CODE_BUILD "
if(NOT VTK_DIR)
  set(VTK_DIR \"${VTK_DIR}\")
endif()
find_package(VTK 9 REQUIRED COMPONENTS IOXML IOLegacy CommonDataModel CommonCore)
")
set(DeformableBiomechanicalModels_EXPORT_CODE_INSTALL "${DeformableBiomechanicalModels_EXPORT_CODE_BUILD}")

# ITK's macros install include/ as it is, so include/itk/ would land one level below the module's installed
# include directory: install the headers flat beside ITK's, and remove the copy one level down.
macro(dbm_install_headers_flat)
  install(FILES ${DBM_PUBLIC_HEADERS} DESTINATION ${DeformableBiomechanicalModels_INSTALL_INCLUDE_DIR}
          COMPONENT Development)
  foreach(_header ${DBM_PUBLIC_HEADERS})
    get_filename_component(_name ${_header} NAME)
    install(CODE "file(REMOVE \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${DeformableBiomechanicalModels_INSTALL_INCLUDE_DIR}/itk/${_name}\")"
            COMPONENT Development)
  endforeach()
  install(CODE "file(GLOB _left \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${DeformableBiomechanicalModels_INSTALL_INCLUDE_DIR}/itk/*\")
if(NOT _left)
  file(REMOVE_RECURSE \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${DeformableBiomechanicalModels_INSTALL_INCLUDE_DIR}/itk\")
endif()" COMPONENT Development)
endmacro()

if(ITK_SOURCE_DIR AND NOT DBM_STANDALONE)
  # Mode 1: inside ITK's source tree (Modules/Remote or Modules/External).
  itk_module_impl()
  dbm_install_headers_flat()
  return()
endif()

find_package(ITK 5.2 REQUIRED)
if(EXISTS "${ITK_CMAKE_DIR}/ITKModuleExternal.cmake" AND NOT DBM_FORCE_STANDALONE)
  # Mode 2: against an ITK build tree; ITK's macros build the library, tests and wrapping.
  list(APPEND CMAKE_MODULE_PATH ${ITK_CMAKE_DIR})
  include(ITKModuleExternal)
  dbm_install_headers_flat()
  return()
endif()

# Mode 3: standalone against an installed ITK (Debian's ITK 5.2.1 ships no ITKModuleExternal.cmake).
# itk-module.cmake stays the single list of ITK dependencies: read it through a local itk_module().
set(DBM_STANDALONE ON)
macro(itk_module _name)
  set(_dbm_mode "")
  set(DBM_ITK_DEPENDS "")
  set(DBM_ITK_TEST_DEPENDS "")
  foreach(_arg ${ARGN})
    if("${_arg}" MATCHES "^(DEPENDS|COMPILE_DEPENDS|PRIVATE_DEPENDS|TEST_DEPENDS|DESCRIPTION|FACTORY_NAMES)$")
      set(_dbm_mode "${_arg}")
    elseif("${_arg}" MATCHES "^(ENABLE_SHARED|EXCLUDE_FROM_DEFAULT)$")
      set(_dbm_mode "")
    elseif(_dbm_mode MATCHES "DEPENDS$" AND NOT _dbm_mode STREQUAL "TEST_DEPENDS")
      list(APPEND DBM_ITK_DEPENDS ${_arg})
    elseif(_dbm_mode STREQUAL "TEST_DEPENDS")
      list(APPEND DBM_ITK_TEST_DEPENDS ${_arg})
    endif()
  endforeach()
endmacro()
include(${CMAKE_CURRENT_SOURCE_DIR}/itk-module.cmake)
# ITKGoogleTest exports no library in Debian's ITK: GoogleTest comes from find_package(GTest).
list(REMOVE_ITEM DBM_ITK_TEST_DEPENDS ITKGoogleTest)
find_package(ITK 5.2 REQUIRED COMPONENTS ${DBM_ITK_DEPENDS} ${DBM_ITK_TEST_DEPENDS})
# The library links its own dependencies only (ITK_LIBRARIES also holds the tests' ITKTestKernel, IO, ...).
set(DBM_ITK_LIBRARIES "")
foreach(_module ${DBM_ITK_DEPENDS})
  list(APPEND DBM_ITK_LIBRARIES ${${_module}_LIBRARIES})
endforeach()
list(REMOVE_DUPLICATES DBM_ITK_LIBRARIES)
# Registers ITK's image/mesh/transform IO factories ("Could not create IO object" otherwise).
include(${ITK_USE_FILE})

include(GNUInstallDirs)
set(DBM_INSTALL_INCLUDE_DIR ${CMAKE_INSTALL_INCLUDEDIR}/DeformableBiomechanicalModels)
set(DBM_INSTALL_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/DeformableBiomechanicalModels)

if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  # The warnings ITK's tree compiles modules with (ITKSetStandardCompilerFlags.cmake), so they show here first.
  set(DBM_WARNING_FLAGS -Wall -Wextra -Wshadow -Wcast-align -Wformat=2 -Wno-format-nonliteral -Wpointer-arith -Wunused
                        -Wwrite-strings -Woverloaded-virtual)
endif()

add_subdirectory(src)
if(DBM_BUILD_FUZZERS)
  add_subdirectory(test/fuzz)
endif()

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(test)
endif()
if(DBM_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

install(DIRECTORY include/itk/ DESTINATION ${DBM_INSTALL_INCLUDE_DIR})
include(CMakePackageConfigHelpers)
configure_package_config_file(CMake/DeformableBiomechanicalModelsConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/DeformableBiomechanicalModelsConfig.cmake
  INSTALL_DESTINATION ${DBM_INSTALL_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/DeformableBiomechanicalModelsConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/DeformableBiomechanicalModelsConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/DeformableBiomechanicalModelsConfigVersion.cmake
        DESTINATION ${DBM_INSTALL_CMAKE_DIR})
install(EXPORT DeformableBiomechanicalModelsTargets NAMESPACE DeformableBiomechanicalModels::
        DESTINATION ${DBM_INSTALL_CMAKE_DIR})
