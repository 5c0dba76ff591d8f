cmake_minimum_required(VERSION 3.16.3)
project(ItkConsumer LANGUAGES C CXX)
# An ITK program as any other: it finds the ITK build that holds the module (built inside ITK's tree or
# against its build tree), links it through ITK_LIBRARIES and relies on ITK's IO factory registration.
find_package(ITK REQUIRED COMPONENTS DeformableBiomechanicalModels ITKIOMeshBase)
include(${ITK_USE_FILE})
add_executable(ItkConsumer ItkConsumer.cxx)
target_link_libraries(ItkConsumer PRIVATE ${ITK_LIBRARIES})
